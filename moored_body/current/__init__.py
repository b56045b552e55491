"""The steady-current layer: statics (Eqs. 14-15, Table 4), stability (Appendix C, Table 5), and the report's
wave-current conditions 1-5.  Depends on :mod:`moored_body.model` and :mod:`moored_body.frequency`.
"""
