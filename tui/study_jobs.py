"""Running a :class:`moored_body.studies.definition.Study` from the TUI: progress, ETA and cancellation.

The study layer (``moored_body.studies.definition``) defines studies and ``moored_body.studies.runner`` runs
them in work units with a progress hook and a cancel check; this module parses the study
form's values and adapts the runner's hooks to the TUI's worker.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

import numpy as np

from moored_body.model.body import Case

from .model import case_values


class StudyCancelled(Exception):
    """The user cancelled the study; nothing partial is returned."""


def parse_values(text: str, to_si: Callable) -> tuple[float, ...]:
    """Sweep values from ``"a, b, c"`` or ``"start:stop:num[:log]"`` (display units) to SI.

    ``to_si`` converts a float or a numpy array from the display unit to SI.

    Raises ValueError with a message naming what is allowed.
    """
    t = text.strip()
    if not t:
        raise ValueError("allowed a list 'a, b, c' or a range 'start:stop:num'. Got: empty")
    if ":" in t:
        parts = [p.strip() for p in t.split(":")]
        if len(parts) not in (3, 4) or (len(parts) == 4 and parts[3] not in ("log", "lin")):
            raise ValueError(f"allowed 'start:stop:num' or 'start:stop:num:log'. Got: {t!r}")
        try:
            a, b, n = float(parts[0]), float(parts[1]), int(parts[2])
        except ValueError:
            raise ValueError(f"allowed numbers in 'start:stop:num' (num an integer). Got: {t!r}") from None
        if not 1 <= n <= 1_000_000:
            raise ValueError(f"num: allowed [1, 1000000]. Got: {n}")
        if len(parts) == 4 and parts[3] == "log":
            if a <= 0 or b <= 0:
                raise ValueError(f"log spacing: allowed start, stop > 0. Got: {t!r}")
            vals = np.geomspace(a, b, n)
        else:
            vals = np.linspace(a, b, n)
        return tuple(np.asarray(to_si(vals), dtype=float).tolist())  # vectorised: a 10^6 range stays cheap
    out = []
    for p in t.replace(";", ",").split(","):
        if not p.strip():
            continue
        try:
            out.append(float(to_si(float(p))))
        except ValueError:
            raise ValueError(f"allowed numbers. Got: {p.strip()!r}") from None
    if not out:
        raise ValueError(f"allowed at least one number. Got: {t!r}")
    return tuple(out)


def case_count(lengths: Sequence[int], mode: str = "grid") -> int:
    """Number of cases of a sweep: product of the axis lengths (grid) or the common length (zip)."""
    if not lengths:
        return 1
    if mode == "zip":
        return lengths[0] if len(set(lengths)) == 1 else 0
    return int(math.prod(lengths))


def run_study(study, *, progress: Callable[[float, int], None] | None = None,
              cancelled: Callable[[], bool] = lambda: False):
    """Run ``study`` with the library's runner (:func:`moored_body.studies.runner.run`, serial, in
    this worker thread); return its :class:`moored_body.studies.archive.StudyResult`.

    ``progress(done, total)`` counts cases x analyses and is called after every work unit and,
    inside a time-domain run, about a hundred times per case (``done`` then fractional).
    When ``cancelled()`` returns True the runner stops at the next unit boundary, or a
    time-domain run at its next progress point, and :class:`StudyCancelled` is raised
    (nothing partial is returned).
    """
    from moored_body.studies import runner as executors

    ex = _WorkerExecutor(progress, cancelled)

    def cb(done: int, total: int, message: str = "") -> None:
        ex.done, ex.total = done, total
        if progress is not None:
            progress(done, total)

    try:
        return executors.run(study, executor=ex, progress=cb, cancel=cancelled)
    except executors.Cancelled as exc:
        raise StudyCancelled(str(exc)) from None


class _WorkerExecutor:
    """The runner's serial executor (:func:`moored_body.studies.runner.compute_unit` for every work
    unit, in this thread), except that a time-domain unit passes a progress hook to
    :func:`moored_body.time_domain.simulate` so that a long run reports progress and can be
    cancelled half-way.  Its arrays are those of ``compute_unit`` (same call, same packing;
    checked bit for bit against :func:`moored_body.studies.runner.run` in the tests)."""

    def __init__(self, progress, cancelled) -> None:
        self.progress, self.cancelled = progress, cancelled
        self.done, self.total = 0, 0

    def map_units(self, study, todo):
        from moored_body.studies import runner as executors

        for u in todo:
            if u.kind == "time_domain":
                yield u, self._time_unit(study, u)
            else:
                yield u, executors.compute_unit(study, u.kind, u.start, u.stop)

    def _time_unit(self, study, u) -> dict[str, np.ndarray]:
        from moored_body.studies.analyses import time_domain

        def hook(fraction: float) -> None:
            if self.cancelled():
                raise StudyCancelled(f"{study.name}: cancelled in time-domain case {u.start}")
            if self.progress is not None:
                self.progress(self.done + fraction * u.size, self.total)

        return time_domain.compute(study, study.analysis("time_domain"), u.start, u.stop, progress=hook)

    def close(self) -> None:
        pass


def make_study(spec: dict):
    """A :class:`moored_body.studies.definition.Study` from :meth:`StudyView.form_spec` (validated by the study
    layer)."""
    from moored_body.studies import definition as st

    kinds = {"natural_frequencies": st.NaturalFrequencyAnalysis, "rao": st.RAOAnalysis,
             "seaway": st.SeawayAnalysis, "time_domain": st.TimeDomainAnalysis, "current": st.CurrentAnalysis}
    base_case: Case = spec["base"]
    settings = {k: dict(v) for k, v in spec.get("settings", {}).items()}
    if "current" in spec["analyses"]:
        # the cable curves (Figures 35-36) at the cases' own net buoyancy B - W = T_s
        swept_t = [v for n, v in spec["axes"] if n == "static_tension"]
        settings.setdefault("current", {}).setdefault(
            "net_buoyancy", tuple(sorted(set(swept_t[0]))) if swept_t else (base_case.body.static_tension,))
    base = {k: v for k, v in case_values(base_case).items() if v is not None and k in st.CASE_PARAMETERS}
    swept = {name for name, _ in spec["axes"]}
    if not base_case.mooring.deep or swept & {"depth", "cable_length"}:
        base.pop("submergence", None)
    for name in swept:
        base.pop(name, None)
    return st.Study(name=spec["name"], title="TUI study: " + (" x ".join(n for n, _ in spec["axes"]) or "base case"),
                    base=base, axes=tuple(st.SweepAxis(name=n, values=v) for n, v in spec["axes"]),
                    analyses=tuple(kinds[k](**analysis_settings(k, settings.get(k, {}))) for k in spec["analyses"]))


def analysis_settings(kind: str, form: dict) -> dict:
    """Keywords of the analysis ``kind`` from the study form's values (SI).

    time_domain: ``duration`` and ``dt`` (s); samples are recorded every
    ``record_every`` steps chosen for at most about :data:`TIME_SAMPLES` samples per run
    (a display choice, not physics).  current: ``speeds`` (m/s), ``net_buoyancy`` (N).  Other kinds take the
    study layer's defaults.
    """
    if kind == "time_domain":
        duration, dt = float(form.get("duration", TIME_DURATION)), float(form.get("dt", TIME_DT))
        steps = duration / dt if dt > 0 else 1.0
        return {"duration": duration, "dt": dt, "record_every": max(1, int(math.ceil(steps / TIME_SAMPLES)))}
    if kind == "current":
        return {k: tuple(form[k]) for k in ("speeds", "net_buoyancy") if k in form}
    return {}


#: short default time-domain run of the Study tab (s) and its step (s): a case takes well under a second
TIME_DURATION = 120.0
TIME_DT = 0.1
#: about this many recorded samples per time-domain run
TIME_SAMPLES = 1000


__all__ = ["StudyCancelled", "parse_values", "case_count", "run_study", "make_study", "analysis_settings",
           "TIME_DURATION", "TIME_DT"]
