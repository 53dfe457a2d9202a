"""What a sweep runs: parameter axes, the points (grid or Latin hypercube), their ids; study files.

A parameter **axis** is a dotted override path (the paths ``load_scenario(path, overrides=...)``
accepts: ``run.duration_s``, ``engine.harmonics[0].amplitude_nm``,
``model.couplings.drag_unloaded.coefficient_nms_rad``) with a :class:`ValueSpec`, plus optional
**linked** paths whose values move with it, item by item (e.g. the engine mean torque that
re-balances a drag: seed 004's T_D4 variants do this).

- ``grid``: the full factorial of the axes (first axis varies slowest), ``prod(len)`` points.
- ``samples`` (N): a Latin hypercube: for axis j, ``u_j = (perm_j + U(0,1)) / N`` with a random
  permutation ``perm_j`` of 0..N-1 (numpy ``default_rng(seed)``, axes drawn in order); a range
  maps ``u`` to [start, stop] (log-uniformly for ``log:``), a list to item ``floor(u * len)``.
  Linked values are interpolated in ``u`` over their grid (a list: the same item).

A **point** = the fixed overrides (``--duration``, study ``set``) + one value per axis and linked
path. Its id is the first 16 hex digits of the sha1 of the point's overrides as JSON with sorted
keys and no spaces (integers as floats), so the same configuration has the same id in every
run, resumed or on Dask.

With ``ensemble`` N (>= 2) every point runs as N **members** (:mod:`.ensemble`: member k runs
``engine.mean_torque_nm`` times ``1 + k * eps``), each a configuration with its own id; the
points and their ids are those of the plan without ``ensemble``.

Study file (YAML; ``scenario`` relative to the study file)::

    name: seed004_td4_drag
    description: free text
    scenario: ../scenarios/mt_rattle_3rd_overdrive.yaml
    mode: grid                  # grid | samples
    samples: 16                 # samples mode only
    seed: 0                     # samples mode; default: the scenario's run.seed
    duration_s: 1.5             # optional: run.duration_s
    metrics: [rattle]           # optional: rattle (default) and/or clunk (000 per shift window)
                                #   and/or indices (every numeric index of the IndexTable)
                                #   and/or sound (loudness, sharpness, roughness per shift window)
    sound_transfer: ../sound/synthetic_sound_p1.csv   # with metrics sound: the sound-transfer set
    ensemble: 16                # optional: N perturbed members per point, mean and 95 % interval
    trend: [gear_5.rattle_index_w]   # optional: metrics the ensemble trend lines judge (default: the overall RI)
    set: {indices.skip_s: 1.0}  # optional fixed overrides
    parameters:
      - path: model.couplings.drag_unloaded.coefficient_nms_rad
        values: [0.0112188, 0.0224376]        # a list, or "start:stop:num" / "log:start:stop:num"
        linked: {engine.mean_torque_nm: [5.39211, 5.79113]}   # optional, one value per value
"""

from __future__ import annotations

import hashlib
import itertools
import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

from transmission_sim.sweep.errors import SweepError
from transmission_sim.sweep.values import ValueSpec, clean_float, parse_values, spec_from_yaml

__all__ = [
    "ENSEMBLE_EPS",
    "Axis",
    "Point",
    "SweepPlan",
    "axes_from_cli",
    "load_study",
    "point_id",
    "scenario_seed",
]

Mode = Literal["grid", "samples"]
METRIC_KINDS = ("rattle", "clunk", "indices", "sound")
"""Metric groups a point can report (``SweepPlan.metrics``; worker.run_point)."""

ENSEMBLE_EPS = 1e-9
"""Default relative step of the ensemble perturbation (:mod:`.ensemble`)."""


@dataclass(frozen=True)
class Axis:
    """One swept parameter.

    Attributes:
        path: Dotted override path.
        spec: Its values.
        linked: ``(path, values)`` moving with it; each ``values`` as long as ``spec.values``.
    """

    path: str
    spec: ValueSpec
    linked: tuple[tuple[str, tuple[Any, ...]], ...] = ()

    def to_dict(self) -> dict[str, Any]:
        return {"path": self.path, "spec": self.spec.text, "kind": self.spec.kind,
                "values": list(self.spec.values), "linked": {p: list(v) for p, v in self.linked}}


@dataclass(frozen=True)
class Point:
    """One configuration of a sweep.

    Attributes:
        id: :func:`point_id` of ``overrides``.
        index: Position in the plan (0-based).
        overrides: Fixed + swept overrides, dotted path -> value.
        coords: Per axis, the index of its value (grid) or -1 (samples).
        member: k of an ensemble member (:mod:`.ensemble`; it shares index and coords with its
            point), ``None`` for a point of the plan.
    """

    id: str
    index: int
    overrides: dict[str, Any]
    coords: tuple[int, ...]
    member: int | None = None


def _id_value(v: Any) -> Any:
    if isinstance(v, int) and not isinstance(v, bool):
        return float(v)  # 1 and 1.0 are the same configuration
    return v


def point_id(overrides: Mapping[str, Any]) -> str:
    """sha1 of ``json.dumps(overrides, sort_keys=True, separators=(",", ":"))``, 16 hex digits.

    Integers are hashed as floats (``1`` and ``1.0`` are the same configuration).
    """
    norm = {k: _id_value(v) for k, v in overrides.items()}
    text = json.dumps(norm, sort_keys=True, separators=(",", ":"), allow_nan=False)
    return hashlib.sha1(text.encode()).hexdigest()[:16]


@dataclass(frozen=True)
class SweepPlan:
    """A sweep: the scenario, the axes, the mode and the fixed overrides.

    Attributes:
        scenario: Scenario YAML path.
        axes: Swept parameters, in order (the first varies slowest in a grid).
        mode: ``"grid"`` or ``"samples"``.
        samples: Number of Latin-hypercube points (samples mode).
        seed: Latin-hypercube seed (samples mode).
        fixed: Overrides applied to every point.
        name: Study name ("" for a command-line sweep).
        metrics: What each point reports: ``rattle`` (rattle indices and losses per mesh) and/or
            ``clunk`` (000 clunk indices per shift-event window, from the housing acceleration)
            and/or ``indices`` (every numeric index of the IndexTable, a superset of ``rattle``)
            and/or ``sound`` (loudness, sharpness and roughness at a microphone per shift-event
            window and for the run, :mod:`transmission_sim.sound.table`).
        sound_transfer: The sound-transfer set of ``sound`` (required with it).
        ensemble: Members per point (>= 2), 0 = one run per point.
        ensemble_eps: Relative torque step between members (> 0).
        ensemble_first: k of the first member (>= 0; another value draws other members).
        trend: Metrics whose trend along the first axis an ensemble sweep states (default: the overall
            rattle index).
    """

    scenario: Path
    axes: tuple[Axis, ...]
    mode: Mode = "grid"
    samples: int = 0
    seed: int = 0
    fixed: dict[str, Any] = field(default_factory=dict)
    name: str = ""
    metrics: tuple[str, ...] = ("rattle",)
    ensemble: int = 0
    ensemble_eps: float = ENSEMBLE_EPS
    ensemble_first: int = 0
    trend: tuple[str, ...] = ("overall_rattle_index_sqrt_w",)
    sound_transfer: Path | None = None

    def __post_init__(self) -> None:
        if not self.axes and (not self.ensemble or self.mode == "samples"):  # an ensemble of one grid point needs none
            raise SweepError("no parameter to sweep: give at least one --set PATH=VALUES")
        if self.ensemble == 1 or self.ensemble < 0:
            raise SweepError(f"ensemble must be >= 2 members (an interval needs two), got {self.ensemble}")
        if not (math.isfinite(self.ensemble_eps) and self.ensemble_eps > 0.0):
            raise SweepError(f"ensemble eps must be a finite number > 0, got {self.ensemble_eps!r}")
        if self.ensemble_first < 0:
            raise SweepError(f"ensemble first member must be >= 0, got {self.ensemble_first}")
        paths = [a.path for a in self.axes] + [p for a in self.axes for p, _ in a.linked]
        dup = sorted({p for p in paths if paths.count(p) > 1})
        if dup:
            raise SweepError(f"parameter {dup[0]!r} is swept twice")
        clash = sorted(set(paths) & set(self.fixed))
        if clash:
            raise SweepError(f"parameter {clash[0]!r} is both swept and fixed")
        bad = [m for m in self.metrics if m not in METRIC_KINDS]
        if bad or not self.metrics:
            raise SweepError(f"metrics: expected one or more of {', '.join(METRIC_KINDS)}, got {list(self.metrics)}")
        if ("sound" in self.metrics) != (self.sound_transfer is not None):
            raise SweepError("sound_transfer: give the sound-transfer set with metrics sound, and only then")
        if self.sound_transfer is not None and not Path(self.sound_transfer).is_file():
            raise SweepError(f"sound_transfer: {self.sound_transfer}: no such file")
        if self.mode not in ("grid", "samples"):
            raise SweepError(f"mode must be grid or samples, got {self.mode!r}")
        if self.mode == "samples" and self.samples < 1:
            raise SweepError(f"--samples must be >= 1, got {self.samples}")
        for a in self.axes:
            for p, v in a.linked:
                if len(v) != len(a.spec.values):
                    raise SweepError(f"linked {p!r} has {len(v)} values, {a.path!r} has "
                                     f"{len(a.spec.values)}")
            if self.mode == "samples" and a.spec.kind != "list" and not a.spec.numeric:
                raise SweepError(f"{a.path}: a range must be numeric")

    @property
    def varied_axes(self) -> tuple[Axis, ...]:
        """Axes that take more than one value (the dimensions of the plots).

        In a grid: more than one value; in samples mode also a range whose ends differ.
        """
        def varies(a: Axis) -> bool:
            if len(a.spec.values) > 1:
                return True
            return self.mode == "samples" and a.spec.kind != "list" and a.spec.start != a.spec.stop

        return tuple(a for a in self.axes if varies(a))

    def points(self) -> list[Point]:
        """The points of the plan, in plan order."""
        if self.mode == "grid":
            combos = itertools.product(*(range(len(a.spec.values)) for a in self.axes))
            rows = [(coords, [self._grid_values(a, i) for a, i in zip(self.axes, coords, strict=True)])
                    for coords in combos]
        else:
            rows = self._lhs_rows()
        points = []
        for index, (coords, per_axis) in enumerate(rows):
            overrides = dict(self.fixed)
            for values in per_axis:
                overrides.update(values)
            points.append(Point(point_id(overrides), index, overrides, tuple(coords)))
        return points

    @staticmethod
    def _grid_values(axis: Axis, i: int) -> dict[str, Any]:
        out = {axis.path: axis.spec.values[i]}
        out.update({p: v[i] for p, v in axis.linked})
        return out

    def _lhs_rows(self) -> list[tuple[tuple[int, ...], list[dict[str, Any]]]]:
        import numpy as np

        n = self.samples
        rng = np.random.default_rng(self.seed)
        columns = []
        for a in self.axes:
            u = (rng.permutation(n) + rng.random(n)) / n
            col = []
            for uk in u:
                col.append(self._lhs_value(a, float(uk)))
            columns.append(col)
        return [(tuple(-1 for _ in self.axes), [c[k] for c in columns]) for k in range(n)]

    @staticmethod
    def _lhs_value(axis: Axis, u: float) -> dict[str, Any]:
        import numpy as np

        spec = axis.spec
        m = len(spec.values)
        if spec.kind == "list":
            i = min(int(math.floor(u * m)), m - 1)
            return SweepPlan._grid_values(axis, i)
        if spec.kind == "log":
            value = math.exp(math.log(spec.start) + u * (math.log(spec.stop) - math.log(spec.start)))
        else:
            value = spec.start + u * (spec.stop - spec.start)
        out: dict[str, Any] = {axis.path: clean_float(value)}
        pos = u * (m - 1)
        for p, v in axis.linked:
            out[p] = clean_float(float(np.interp(pos, np.arange(m), np.asarray(v, dtype=float))))
        return out

    def to_dict(self) -> dict[str, Any]:
        """Plain dict of the plan (what results.json and sweep.json record)."""
        return {"name": self.name, "scenario": str(self.scenario), "mode": self.mode,
                "samples": self.samples if self.mode == "samples" else None,
                "seed": self.seed if self.mode == "samples" else None,
                "fixed_overrides": dict(self.fixed), "parameters": [a.to_dict() for a in self.axes],
                "metric_kinds": list(self.metrics),
                **({"ensemble": {"runs": self.ensemble, "eps": self.ensemble_eps, "first": self.ensemble_first,
                                 "perturbation": "engine.mean_torque_nm * (1 + k * eps), "
                                                 "k = first .. first + runs - 1"}}
                   if self.ensemble else {})}


def _split_assignment(item: str, flag: str) -> tuple[str, str]:
    if "=" not in item:
        raise SweepError(f"{flag} {item!r}: expected PATH=VALUES")
    path, values = item.split("=", 1)
    path = path.strip()
    if not path:
        raise SweepError(f"{flag} {item!r}: empty PATH")
    return path, values


def axes_from_cli(items: Sequence[tuple[str, str]]) -> tuple[Axis, ...]:
    """Axes from ``--set PATH=VALUES`` / ``--link PATH=VALUES`` in command-line order.

    ``--link`` attaches its path to the axis of the ``--set`` before it; its VALUES must have as
    many values as that axis.

    Args:
        items: ``("set" | "link", "PATH=VALUES")`` in the order given.

    Raises:
        SweepError: Naming the argument.
    """
    axes: list[Axis] = []
    for kind, item in items:
        flag = f"--{kind}"
        path, text = _split_assignment(item, flag)
        spec = parse_values(text, f"{flag} {item}")
        if kind == "set":
            axes.append(Axis(path, spec))
            continue
        if not axes:
            raise SweepError(f"{flag} {item}: --link must follow the --set it moves with")
        prev = axes[-1]
        if len(spec.values) != len(prev.spec.values):
            raise SweepError(f"{flag} {item}: {len(spec.values)} values, but --set {prev.path} has "
                             f"{len(prev.spec.values)}")
        axes[-1] = Axis(prev.path, prev.spec, prev.linked + ((path, spec.values),))
    return tuple(axes)


def load_study(path: Path | str) -> SweepPlan:
    """Read a study file (module docstring) into a plan; ``seed`` absent = the scenario's run.seed.

    Raises:
        SweepError: ``"<file>: <key>: <what>"``.
    """
    import yaml

    path = Path(path)
    try:
        raw = yaml.safe_load(path.read_text())
    except FileNotFoundError:
        raise SweepError(f"{path}: study file does not exist") from None
    except yaml.YAMLError as err:
        raise SweepError(f"{path}: not valid YAML: {err}") from err
    if not isinstance(raw, dict):
        raise SweepError(f"{path}: expected a mapping")
    known = {"name", "description", "scenario", "mode", "samples", "seed", "duration_s", "set", "parameters",
             "metrics", "ensemble", "trend", "sound_transfer"}
    unknown = sorted(set(raw) - known)
    if unknown:
        raise SweepError(f"{path}: {unknown[0]}: unknown key (keys: {', '.join(sorted(known))})")
    if not isinstance(raw.get("scenario"), str):
        raise SweepError(f"{path}: scenario: expected the scenario file (relative to the study file)")
    scenario = Path(raw["scenario"])
    if not scenario.is_absolute():
        scenario = path.parent / scenario
    fixed = raw.get("set") or {}
    if not isinstance(fixed, dict):
        raise SweepError(f"{path}: set: expected a mapping of dotted path -> value")
    fixed = {str(k): v for k, v in fixed.items()}
    if raw.get("duration_s") is not None:
        fixed["run.duration_s"] = float(raw["duration_s"])
    params = raw.get("parameters")
    if not isinstance(params, list) or not params:
        raise SweepError(f"{path}: parameters: expected a non-empty list")
    axes = []
    for i, p in enumerate(params):
        key = f"parameters[{i}]"
        if not isinstance(p, dict) or not isinstance(p.get("path"), str) or "values" not in p:
            raise SweepError(f"{path}: {key}: expected {{path: ..., values: ..., linked: {{...}}}}")
        extra = sorted(set(p) - {"path", "values", "linked", "description"})
        if extra:
            raise SweepError(f"{path}: {key}.{extra[0]}: unknown key")
        spec = spec_from_yaml(p["values"], f"{path}: {key}.values")
        linked = []
        for lp, lv in (p.get("linked") or {}).items():
            lspec = spec_from_yaml(lv, f"{path}: {key}.linked.{lp}")
            if len(lspec.values) != len(spec.values):
                raise SweepError(f"{path}: {key}.linked.{lp}: {len(lspec.values)} values, "
                                 f"{p['path']} has {len(spec.values)}")
            linked.append((str(lp), lspec.values))
        axes.append(Axis(p["path"], spec, tuple(linked)))
    mode = raw.get("mode", "grid")
    metrics = raw.get("metrics", ["rattle"])
    if not isinstance(metrics, list) or not all(isinstance(m, str) for m in metrics):
        raise SweepError(f"{path}: metrics: expected a list of {', '.join(METRIC_KINDS)}")
    samples = int(raw.get("samples", 0) or 0)
    seed = raw.get("seed")
    ensemble = raw.get("ensemble", 0)
    if "ensemble" in raw and (isinstance(ensemble, bool) or not isinstance(ensemble, int) or ensemble < 2):
        raise SweepError(f"{path}: ensemble: expected a number of members >= 2, got {ensemble!r}")
    trend = raw.get("trend", ["overall_rattle_index_sqrt_w"])
    if not isinstance(trend, list) or not trend or not all(isinstance(t, str) for t in trend):
        raise SweepError(f"{path}: trend: expected a list of metric names (e.g. gear_5.rattle_index_w), got {trend!r}")
    sound = raw.get("sound_transfer")
    if sound is not None and not isinstance(sound, str):
        raise SweepError(f"{path}: sound_transfer: expected a file (relative to the study file), got {sound!r}")
    sound_path = None if sound is None else (Path(sound) if Path(sound).is_absolute() else path.parent / sound)
    try:
        return SweepPlan(scenario=scenario, axes=tuple(axes), mode=mode, samples=samples, sound_transfer=sound_path,
                         seed=int(seed) if seed is not None else scenario_seed(scenario, fixed),
                         fixed=fixed, name=str(raw.get("name", path.stem)), metrics=tuple(metrics),
                         ensemble=ensemble, trend=tuple(trend))
    except SweepError as err:
        raise SweepError(f"{path}: {err}") from err


def scenario_seed(scenario: Path, fixed: Mapping[str, Any]) -> int:
    """``run.seed`` of the scenario with the fixed overrides (the default Latin-hypercube seed).

    Raises:
        SweepError: The scenario does not load (its ModelError message).
    """
    from transmission_sim.model import ModelError, load_scenario

    try:
        return int(load_scenario(scenario, overrides=dict(fixed)).run.seed)
    except ModelError as err:
        raise SweepError(str(err)) from err
    except FileNotFoundError as err:
        raise SweepError(f"{scenario}: scenario file does not exist") from err
