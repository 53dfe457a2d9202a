"""Ensemble statistics of rattle indices: the mean over N runs and its confidence interval (issue 19).

Rattle is chaotic: two runs whose engine torque differs by 1 part in 1e9 reach different
trajectories within a fraction of a second, and the rattle index of the unloaded gear of seed 004
drag case II differs by up to 79 % between them over a 1 s window. A single run's index is one
draw of a random quantity; what is reproducible is its distribution over an ensemble of runs of
the same configuration, summarized here by the mean, the sample standard deviation and a
confidence interval of the mean. How the members are made: :mod:`transmission_sim.sweep.ensemble`.

For one metric with finite values x_1 .. x_n over the members (a member without a finite value,
NaN or ``None``, is left out and counted as ``missing``):

- mean ``x_bar = (1/n) * sum_i x_i``;
- sample standard deviation ``s = sqrt(sum_i (x_i - x_bar)^2 / (n - 1))`` (``ddof = 1``);
- confidence interval of the mean (Student t, n - 1 degrees of freedom, confidence c = 0.95)::

      x_bar -+ t_{(1 + c) / 2, n - 1} * s / sqrt(n)

  (Student 1908; NIST/SEMATECH e-Handbook of Statistical Methods, section 1.3.5.2 "Confidence
  Limits for the Mean"); ``t`` from ``scipy.stats.t.ppf``, e.g. t_{0.975, 4} = 2.776. It
  assumes independent members and a mean that is close to normal (central limit theorem); the
  members of a chaotic case are treated as independent draws, which tests/sweep/test_ensemble.py
  checks against an independent set of members. n < 2: s and the interval are NaN.

Per mesh, the **impact condition** (:mod:`.indices`) of the members is counted (none /
single-sided / double-sided) and the **majority** condition is the most frequent one; a tie goes to
the more severe condition (double-sided > single-sided > none), so a tie never reports less rattle
than some members show.

A trend between two configurations is claimed only where their intervals separate
(:func:`intervals_separate`, :func:`trend`): overlapping intervals say the ensemble cannot tell
the two apart at this N.

Members are flat metric mappings, ``"<mesh>.<field>"`` and ``"overall_rattle_index_sqrt_w"`` /
``"total_power_loss_w"`` -> number, ``"<mesh>.impact_condition"`` -> condition: what
:func:`index_metrics` makes of an :class:`~.indices.IndexTable` (the sweep's ``metrics_of`` is
it with a subset of the fields), so sweep results and tables both feed :func:`ensemble_stats`.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, fields
from typing import Any, Literal

import numpy as np

from transmission_sim.analysis.errors import AnalysisError
from transmission_sim.analysis.indices import ImpactCondition, IndexTable, MeshIndices

__all__ = [
    "CONDITIONS",
    "CONFIDENCE",
    "INDEX_FIELDS",
    "OVERALL_KEY",
    "ConditionCounts",
    "EnsembleStats",
    "MetricStats",
    "Trend",
    "ensemble_stats",
    "index_metrics",
    "intervals_separate",
    "metric_stats",
    "stats_of_tables",
    "trend",
]

CONFIDENCE = 0.95
"""Default confidence of the interval of the mean."""

CONDITIONS: tuple[ImpactCondition, ...] = ("none", "single-sided", "double-sided")
"""Impact conditions, least to most severe (the tie order of the majority)."""

CONDITION_SUFFIX = ".impact_condition"
OVERALL_KEY = "overall_rattle_index_sqrt_w"
"""Metric key of the overall rattle index (the one a sweep's trend line judges)."""
TOTAL_LOSS_KEY = "total_power_loss_w"

Trend = Literal["up", "down", "none"]
"""``up`` / ``down``: the second interval lies wholly above / below the first; ``none``: no claim."""

INDEX_FIELDS = tuple(f.name for f in fields(MeshIndices) if f.name not in ("name", "half_backlash_m"))
"""Fields of :class:`~.indices.MeshIndices` that are indices (not the name, not the backlash: an input)."""


def _finite_or_none(x: Any) -> Any:
    if isinstance(x, float) and not math.isfinite(x):
        return None
    return x


def index_metrics(table: IndexTable, mesh_fields: Sequence[str] = INDEX_FIELDS) -> dict[str, Any]:
    """The indices of ``table`` as a flat metric mapping (NaN -> ``None``).

    Keys: ``overall_rattle_index_sqrt_w``, ``total_power_loss_w``, then per mesh (model order)
    ``<mesh>.<field>`` for each of ``mesh_fields`` (default :data:`INDEX_FIELDS`: every index,
    ``impact_condition`` included; the sweep's ``metrics_of`` passes its subset).
    """
    out: dict[str, Any] = {
        OVERALL_KEY: _finite_or_none(float(table.overall_rattle_index)),
        TOTAL_LOSS_KEY: _finite_or_none(float(table.total_power_loss_w)),
    }
    for m in table.meshes:
        for name in mesh_fields:
            out[f"{m.name}.{name}"] = _finite_or_none(getattr(m, name))
    return out


@dataclass(frozen=True)
class MetricStats:
    """Mean, sample std and confidence interval of one metric over the members (module docstring).

    Attributes:
        name: Metric key (``<mesh>.rattle_index_w``, ...; the unit is in the name).
        n: Members with a finite value.
        missing: Members without one (NaN, ``None`` or absent).
        mean: x_bar (unit of the metric); NaN if n = 0.
        std: Sample standard deviation s (ddof 1); NaN if n < 2.
        ci_low, ci_high: x_bar -+ t_{(1+c)/2, n-1} s / sqrt(n); NaN if n < 2.
        confidence: c (-).
    """

    name: str
    n: int
    missing: int
    mean: float
    std: float
    ci_low: float
    ci_high: float
    confidence: float

    @property
    def interval(self) -> tuple[float, float]:
        """``(ci_low, ci_high)``."""
        return (self.ci_low, self.ci_high)

    @property
    def half_width(self) -> float:
        """t_{(1+c)/2, n-1} * s / sqrt(n) (unit of the metric)."""
        return 0.5 * (self.ci_high - self.ci_low)

    @property
    def relative_half_width(self) -> float:
        """half_width / |mean| (-); NaN for a zero or undefined mean."""
        return self.half_width / abs(self.mean) if self.mean != 0.0 else math.nan

    def contains(self, value: float) -> bool:
        """``ci_low <= value <= ci_high`` (False when the interval is undefined)."""
        return bool(self.ci_low <= value <= self.ci_high)

    def to_dict(self) -> dict[str, Any]:
        """Plain dict, NaN -> ``None``."""
        return {"name": self.name, "n": self.n, "missing": self.missing,
                "mean": _finite_or_none(self.mean), "std": _finite_or_none(self.std),
                "ci_low": _finite_or_none(self.ci_low), "ci_high": _finite_or_none(self.ci_high),
                "confidence": self.confidence}

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> MetricStats:
        """Inverse of :meth:`to_dict` (``None`` -> NaN)."""
        def num(key: str) -> float:
            return math.nan if d.get(key) is None else float(d[key])

        return cls(str(d["name"]), int(d["n"]), int(d["missing"]), num("mean"), num("std"), num("ci_low"),
                   num("ci_high"), float(d["confidence"]))


def _check_confidence(confidence: float) -> float:
    c = float(confidence)
    if not 0.0 < c < 1.0:
        raise AnalysisError(f"confidence must lie in (0, 1), got {confidence!r}")
    return c


def metric_stats(name: str, values: Sequence[Any], confidence: float = CONFIDENCE) -> MetricStats:
    """:class:`MetricStats` of ``values`` (one per member; NaN / ``None`` are missing).

    Raises:
        AnalysisError: ``confidence`` not in (0, 1), or a value that is not a number.
    """
    from scipy.stats import t as student_t

    c = _check_confidence(confidence)
    finite = []
    for v in values:
        if v is None:
            continue
        if isinstance(v, bool) or not isinstance(v, int | float | np.integer | np.floating):
            raise AnalysisError(f"metric {name!r}: value {v!r} is not a number")
        if math.isfinite(float(v)):
            finite.append(float(v))
    x = np.asarray(finite, dtype=np.float64)
    n = int(x.size)
    mean = float(np.mean(x)) if n else math.nan
    std = low = high = math.nan
    if n >= 2:
        std = float(np.std(x, ddof=1))
        half = float(student_t.ppf(0.5 * (1.0 + c), n - 1)) * std / math.sqrt(n)
        low, high = mean - half, mean + half
    return MetricStats(name, n, len(values) - n, mean, std, low, high, c)


@dataclass(frozen=True)
class ConditionCounts:
    """How many members of the ensemble show each impact condition on one mesh.

    Attributes:
        mesh: Mesh (coupling) name.
        none, single_sided, double_sided: Member counts per condition.
        missing: Members without a condition for this mesh.
    """

    mesh: str
    none: int
    single_sided: int
    double_sided: int
    missing: int = 0

    @property
    def counts(self) -> dict[ImpactCondition, int]:
        """Condition -> count, least to most severe."""
        return {"none": self.none, "single-sided": self.single_sided, "double-sided": self.double_sided}

    @property
    def majority(self) -> ImpactCondition | None:
        """The most frequent condition, ties to the more severe; ``None`` with no members."""
        counts = self.counts
        if not any(counts.values()):
            return None
        return max(reversed(CONDITIONS), key=lambda c: counts[c])  # max keeps the first of a tie

    def to_dict(self) -> dict[str, Any]:
        return {"mesh": self.mesh, **self.counts, "missing": self.missing, "majority": self.majority}


def _condition_counts(mesh: str, values: Sequence[Any]) -> ConditionCounts:
    bad = [v for v in values if v is not None and v not in CONDITIONS]
    if bad:
        raise AnalysisError(f"{mesh}{CONDITION_SUFFIX}: {bad[0]!r} is not one of {', '.join(CONDITIONS)}")
    return ConditionCounts(mesh, sum(v == "none" for v in values), sum(v == "single-sided" for v in values),
                           sum(v == "double-sided" for v in values), sum(v is None for v in values))


def _fmt_interval(s: MetricStats | None, fmt: str = "{:.4g}") -> str:
    if s is None or not math.isfinite(s.mean):
        return "-"
    if not math.isfinite(s.ci_low):
        return fmt.format(s.mean)
    return f"{fmt.format(s.mean)} [{fmt.format(s.ci_low)}, {fmt.format(s.ci_high)}]"


def _fmt_percent(s: MetricStats | None) -> str:
    if s is None or not math.isfinite(s.relative_half_width):
        return "-"
    return f"{100.0 * s.relative_half_width:.1f} %"


@dataclass(frozen=True)
class EnsembleStats:
    """Statistics of every metric and the impact conditions over the members of an ensemble.

    Attributes:
        runs: Members (including those without a value for some metric).
        confidence: c of every interval (-).
        metrics: Per numeric metric, in key order of the first member that has it.
        conditions: Per mesh with an impact condition, in mesh order.
    """

    runs: int
    confidence: float
    metrics: tuple[MetricStats, ...]
    conditions: tuple[ConditionCounts, ...]

    @property
    def meshes(self) -> tuple[str, ...]:
        """Meshes with an impact condition (model order)."""
        return tuple(c.mesh for c in self.conditions)

    def get(self, name: str) -> MetricStats | None:
        """The statistics of metric ``name``, ``None`` if no member has it."""
        for s in self.metrics:
            if s.name == name:
                return s
        return None

    def metric(self, name: str) -> MetricStats:
        """The statistics of metric ``name``.

        Raises:
            AnalysisError: No member has it (the message lists a few that exist).
        """
        s = self.get(name)
        if s is None:
            known = ", ".join(m.name for m in self.metrics[:6])
            raise AnalysisError(f"no metric {name!r} in the ensemble (metrics: {known}, ...)")
        return s

    _COLUMNS = (
        ("RI [W]", "rattle_index_w"),
        ("+-", "rattle_index_w"),
        ("acc p-p [m/s^2]", "rel_acceleration_ptp_m_s2"),
        ("impacts [-]", "impact_count"),
    )

    def to_text(self) -> str:
        """Aligned table: per mesh mean [interval] of RI, relative acceleration p-p and impact count,
        the relative half-width of RI, the condition counts and the majority; then the overall values."""
        pct = round(100 * self.confidence)
        headers = ["mesh", *(h for h, _ in self._COLUMNS), "none/single/double", "majority"]
        rows = []
        for c in self.conditions:
            cells = [c.mesh]
            for head, field in self._COLUMNS:
                s = self.get(f"{c.mesh}.{field}")
                cells.append(_fmt_percent(s) if head == "+-" else _fmt_interval(s))
            cells += [f"{c.none}/{c.single_sided}/{c.double_sided}", c.majority or "-"]
            rows.append(cells)
        widths = [max(len(h), *(len(r[i]) for r in rows)) if rows else len(h) for i, h in enumerate(headers)]

        def line(cells: list[str]) -> str:
            return "  ".join(x.ljust(w) if i in (0, len(cells) - 1) else x.rjust(w)
                             for i, (x, w) in enumerate(zip(cells, widths, strict=True))).rstrip()

        out = [f"ensemble of {self.runs} runs: mean [{pct} % interval of the mean, Student t]; "
               f"+- = half-width / mean of RI",
               line(headers), line(["-" * w for w in widths]), *(line(r) for r in rows)]
        overall = self.get(OVERALL_KEY)
        out.append(f"overall rattle index RI_overall (002 eq. 24): {_fmt_interval(overall)} W^0.5 "
                   f"(+- {_fmt_percent(overall)})")
        out.append(f"total power loss: {_fmt_interval(self.get(TOTAL_LOSS_KEY))} W")
        return "\n".join(out) + "\n"

    def to_dict(self) -> dict[str, Any]:
        """Plain dict: runs, confidence, ``metrics`` (name -> stats), ``conditions`` (mesh -> counts)."""
        return {"runs": self.runs, "confidence": self.confidence,
                "metrics": {s.name: s.to_dict() for s in self.metrics},
                "conditions": {c.mesh: c.to_dict() for c in self.conditions}}

    def to_json(self, indent: int | None = 2) -> str:
        """JSON text of :meth:`to_dict` (strict JSON: NaN written as null)."""
        return json.dumps(self.to_dict(), indent=indent, allow_nan=False)


def ensemble_stats(members: Sequence[Mapping[str, Any]], confidence: float = CONFIDENCE) -> EnsembleStats:
    """Statistics of flat metric mappings, one per member (module docstring).

    Numbers -> :class:`MetricStats`; ``<mesh>.impact_condition`` -> :class:`ConditionCounts`;
    other strings (labels) are ignored. A key absent from a member counts as missing there.

    Raises:
        AnalysisError: Bad ``confidence``, a metric mixing numbers and text, or an unknown condition.
    """
    _check_confidence(confidence)
    keys: list[str] = []
    for m in members:
        keys.extend(k for k in m if k not in keys)
    metrics, conditions = [], []
    for key in keys:
        values = [m.get(key) for m in members]
        if key.endswith(CONDITION_SUFFIX):
            conditions.append(_condition_counts(key[: -len(CONDITION_SUFFIX)], values))
        elif any(isinstance(v, str) for v in values) and all(v is None or isinstance(v, str) for v in values):
            continue  # a label, not a metric
        else:
            metrics.append(metric_stats(key, values, confidence))
    return EnsembleStats(len(members), float(confidence), tuple(metrics), tuple(conditions))


def stats_of_tables(tables: Sequence[IndexTable], confidence: float = CONFIDENCE) -> EnsembleStats:
    """:func:`ensemble_stats` of every index (:func:`index_metrics`) of N runs' tables."""
    return ensemble_stats([index_metrics(t) for t in tables], confidence)


def intervals_separate(a: tuple[float, float], b: tuple[float, float]) -> bool:
    """True if the closed intervals ``a = (low, high)`` and ``b`` have no point in common.

    An undefined (NaN) end never separates: no claim can be made from it.
    """
    (a_low, a_high), (b_low, b_high) = a, b
    return bool(a_high < b_low or b_high < a_low)


def trend(a: MetricStats, b: MetricStats) -> Trend:
    """From configuration ``a`` to ``b``: ``up`` / ``down`` where the intervals separate, else ``none``."""
    if not intervals_separate(a.interval, b.interval):
        return "none"
    return "up" if b.ci_low > a.ci_high else "down"
