"""FMI 2.0 Co-Simulation FMU of the moored body (installed as ``moored_body.fmu``).

* :mod:`.build` builds ``MooredBody.fmu`` with pythonfmu (bundling the ``moored_body`` core) and
  the example's ``TidalCurrent.fmu``, and completes their model descriptions with units;
* :mod:`.moored_body_slave` is the slave, a thin adapter over :class:`moored_body.time_domain.Simulator`;
* :mod:`.cosim` runs the FMUs in OSP libcosim (``libcosimpy``).

Nothing here is imported by the core; pythonfmu and libcosimpy are imported only when used.
"""

from .build import FmuBuildError, build_example, build_fmu, build_tidal_current_fmu

__all__ = ["FmuBuildError", "build_example", "build_fmu", "build_tidal_current_fmu"]
