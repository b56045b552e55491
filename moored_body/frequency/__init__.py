"""The frequency-domain layer: RAOs with equivalent-linearised drag (Eqs. 5-11), natural frequencies
(:mod:`.rao`), and the irregular-sea statistics (Eq. 12, :mod:`.seaway`).  Depends on :mod:`moored_body.model`.

The names are exported by ``moored_body`` itself (``moored_body.rao``, ``moored_body.significant``); this
package re-exports nothing, so that ``moored_body.frequency.rao`` is always the module.
"""
