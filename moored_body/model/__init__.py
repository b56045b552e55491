"""The model layer: units, errors, hull geometry, body and mooring, waves, strip hydrodynamics.

Depends on nothing else in the package (numpy and scipy only).
"""
