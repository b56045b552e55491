"""Native FMI 2.0 and FMI 3.0 Co-Simulation FMUs of the moored body (installed as ``moored_body.fmu``).

* :mod:`.variables` is the variable table (the FMUs' contract), :mod:`.model_description` writes the
  model descriptions and the C table from it, :mod:`.documentation` the FMU's index.html;
* :mod:`.build` builds ``MooredBody.fmu`` / ``MooredBody3.fmu`` (and the example's ``TidalCurrent.fmu``)
  with :mod:`.compile` (zig cc for five platforms, cached) and checks each binary with :mod:`.exports`;
* :mod:`.cosim` runs FMUs in OSP libcosim (``libcosimpy``).

The C sources are in ``native/`` (model, instance layer, fmi2.c, fmi3.c). Nothing here is imported by the core;
fmpy, ziglang and libcosimpy are imported only when used.
"""

from .build import FmuBuildError, build_example, build_fmu, build_fmus, build_tidal_current_fmu

__all__ = ["FmuBuildError", "build_example", "build_fmu", "build_fmus", "build_tidal_current_fmu"]
