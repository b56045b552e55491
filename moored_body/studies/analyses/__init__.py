"""One module per study analysis, each following :class:`~moored_body.studies.analyses.base.AnalysisModule`:
its spec, the work units it is cut into, ``compute`` and its dataset layout (with units)."""

from __future__ import annotations

from . import current, natural_frequencies, rao, seaway, spectrum, time_domain
from .base import AnalysisModule, Layout

#: analysis kind -> its module (the runner and the archive schema look analyses up here)
REGISTRY: dict[str, AnalysisModule] = {m.KIND: m for m in (natural_frequencies, rao, seaway, time_domain, current,
                                                           spectrum)}
#: analysis kind -> its spec dataclass
SPECS: dict[str, type] = {k: m.Spec for k, m in REGISTRY.items()}

__all__ = ["REGISTRY", "SPECS", "AnalysisModule", "Layout"]
