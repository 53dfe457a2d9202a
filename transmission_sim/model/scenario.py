"""Scenario YAML (config/scenarios/*.yaml) -> typed :class:`Scenario`.

Resolution order (later wins)::

    base scenario (recursively, its own overrides applied)  <-  this file's keys  <-
    this file's ``overrides``  <-  ``overrides`` argument (command line)

Mappings merge key by key, lists are replaced. Paths (``model``, ``tcu.path``, ``housing.frf``)
are relative to the file that wrote them. Override paths starting with ``model.`` address the
model file's content (bodies and couplings by name), e.g.
``model.couplings.drag_od.coefficient_nms_rad``; all others address the scenario, e.g.
``run.duration_s`` or ``engine.harmonics[0].amplitude_nm``.

Run-setting checks: ``exchange_step_s`` is an integer multiple of ``substep_s``;
``samples_per_step = exchange_step_s * output_rate_hz`` is an integer >= 1 that divides the
substeps per step.
"""

from __future__ import annotations

import copy
import csv
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

import numpy as np

from .compile import CompiledModel
from .errors import ModelError
from .fields import Asked, Fields
from .overrides import apply_overrides
from .replay import ReplayOptions
from .schema import ModelDescription, model_from_dict
from .signals import EngineInput, InitialState, TcuInput
from .simulator import step_counts
from .yamlio import read_yaml

__all__ = [
    "EngineRamp",
    "EngineSettings",
    "HousingSettings",
    "IndicesSettings",
    "InitialSettings",
    "RunSettings",
    "Scenario",
    "TcuSchedule",
    "TcuSettings",
    "load_scenario",
    "model_tree_of",
]

MAX_STEPS = 10**9
"""Most exchange steps a run may have (11.6 days at 1 ms; a step's sim time in ns stays far inside
int64)."""
_COMMAND_KEYS = ("engine_torque_request_nm", "throttle", "brake_pressure_pa")


@dataclass(frozen=True)
class RunSettings:
    """``run:`` - integration and exchange settings."""

    duration_s: float
    exchange_step_s: float = 1.0e-3
    substep_s: float = 1.0e-5
    output_rate_hz: float = 20000.0
    contact: Literal["exact", "smoothed"] | None = None
    sigma_1_m: float | None = None
    seed: int = 0
    lockstep_timeout_s: float = 10.0

    @property
    def substeps_per_step(self) -> int:
        return step_counts(self.exchange_step_s, self.substep_s, self.output_rate_hz)[0]

    @property
    def samples_per_step(self) -> int:
        return step_counts(self.exchange_step_s, self.substep_s, self.output_rate_hz)[1]

    @property
    def n_steps(self) -> int:
        """Exchange steps in ``duration_s`` (rounded to the nearest step)."""
        return int(round(self.duration_s / self.exchange_step_s))


@dataclass(frozen=True)
class EngineHarmonic:
    order: float
    amplitude_nm: float
    phase_rad: float = 0.0


@dataclass(frozen=True)
class EngineRamp:
    """``engine.ramp:`` - linear scale of every harmonic amplitude over time (002 bench ramp).

    ``scale(t) = from_scale + (to_scale - from_scale) * clip((t - start_s) / (end_s - start_s), 0, 1)``
    (held per exchange step, evaluated at the step's start time).
    """

    start_s: float
    end_s: float
    from_scale: float = 0.0
    to_scale: float = 1.0

    def scale(self, time_s: float) -> float:
        x = min(max((time_s - self.start_s) / (self.end_s - self.start_s), 0.0), 1.0)
        return self.from_scale + (self.to_scale - self.from_scale) * x


@dataclass(frozen=True)
class EngineSettings:
    """``engine:`` - mean torque and crank-angle harmonics (004 eq. 21) on ``body``."""

    body: str
    mean_torque_nm: float
    harmonics: tuple[EngineHarmonic, ...] = ()
    ramp: EngineRamp | None = None


@dataclass(frozen=True)
class InitialSettings:
    """``initial:`` - engine-body speed and whether to start from static equilibrium."""

    speed_rpm: float = 0.0
    static_equilibrium: bool = True
    body_speeds_rpm: tuple[tuple[str, float], ...] = ()  # pinned speeds of bodies the constraints leave free


@dataclass(frozen=True, eq=False)
class TcuSchedule:
    """A CSV TCU schedule: zero-order hold of each row from its ``time_s``.

    Column names: ``time_s`` (s, strictly increasing), ``engine_torque_request_nm``, ``throttle``,
    ``brake_pressure_pa``, ``clutch.<name>`` (capacity N m), ``sleeve.<name>`` (position m).
    Before the first row the first row holds.
    """

    path: Path
    time_s: np.ndarray
    columns: tuple[str, ...]
    values: np.ndarray  # (rows, columns)

    def row_at(self, time_s: float) -> int:
        return max(int(np.searchsorted(self.time_s, time_s, side="right")) - 1, 0)


@dataclass(frozen=True, eq=False)
class TcuSettings:
    """``tcu:`` - constant command, CSV schedule, bag replay (handled by the bag layer), or
    ``external``: a TCU outside this package publishes /tcu/command (HIL); ``command`` is then the
    command held until its first message arrives (realtime mode). ``controller``: the closed-loop
    controller of ``transmission_sim.control`` (``command`` is its step 0; ``controller`` holds the
    other keys of ``tcu:``, checked against the model when the controller is built)."""

    kind: Literal["constant", "csv", "bag", "external", "controller"]
    command: TcuInput = field(default_factory=TcuInput)
    path: Path | None = None
    schedule: TcuSchedule | None = None
    replay: ReplayOptions = field(default_factory=ReplayOptions)  # csv / bag only (replay.py)
    controller: Mapping[str, Any] = field(default_factory=dict)  # controller only (control/params.py)


@dataclass(frozen=True)
class HousingSettings:
    """``housing:`` - carried for the housing estimator (frf path resolved)."""

    frf: Path | None = None
    output_rate_hz: float | None = None


@dataclass(frozen=True)
class IndicesSettings:
    """``indices:`` - offline index settings."""

    skip_s: float = 0.0
    exclude: tuple[str, ...] = ()  # couplings left out of the overall rattle index and the summed loss


@dataclass(frozen=True, eq=False)
class Scenario:
    """A resolved, validated scenario."""

    name: str
    description: str
    source_path: Path
    model: ModelDescription
    run: RunSettings
    engine: EngineSettings
    initial: InitialSettings
    tcu: TcuSettings
    housing: HousingSettings
    indices: IndicesSettings
    resolved: Mapping[str, Any]  # the merged YAML tree after overrides (paths made absolute)

    def engine_input(self, step: int, time_s: float) -> EngineInput:  # noqa: ARG002 - depends on time only
        """Engine excitation for the step starting at ``time_s`` (pure): the harmonic amplitudes
        times ``engine.ramp`` scale at ``time_s`` (1 without a ramp)."""
        h = self.engine.harmonics
        k = 1.0 if self.engine.ramp is None else self.engine.ramp.scale(time_s)
        return EngineInput(
            mean_torque_nm=self.engine.mean_torque_nm,
            order=[x.order for x in h],
            amplitude_nm=[k * x.amplitude_nm for x in h],
            phase_rad=[x.phase_rad for x in h],
        )

    def tcu_input(self, step: int, time_s: float) -> TcuInput:  # noqa: ARG002
        """TCU command for the step starting at ``time_s`` (constant, or CSV zero-order hold)."""
        if self.tcu.kind == "constant":
            return self.tcu.command
        if self.tcu.kind == "bag":
            raise ModelError(
                self.source_path, "tcu.kind", "bag replay is handled by the bag layer (transmission_sim.bag)"
            )
        if self.tcu.kind == "external":
            raise ModelError(
                self.source_path, "tcu.kind", "external: the commands come from an external TCU over /tcu/command"
            )
        if self.tcu.kind == "controller":
            raise ModelError(self.source_path, "tcu.kind", "controller: the commands come from the closed-loop "
                             "controller (transmission_sim.control), step by step from the driveline state")
        sch = self.tcu.schedule
        assert sch is not None
        row = sch.values[sch.row_at(time_s)]
        base = self.tcu.command
        vals = dict(zip(sch.columns, row))
        clutches = dict(zip(base.clutch_names, base.clutch_capacity_nm))
        sleeves = dict(zip(base.sleeve_names, base.sleeve_position_m))
        for col, v in vals.items():
            if col.startswith("clutch."):
                clutches[col[7:]] = v
            elif col.startswith("sleeve."):
                sleeves[col[7:]] = v
        return TcuInput(
            engine_torque_request_nm=float(vals.get("engine_torque_request_nm", base.engine_torque_request_nm)),
            throttle=float(vals.get("throttle", base.throttle)),
            brake_pressure_pa=float(vals.get("brake_pressure_pa", base.brake_pressure_pa)),
            clutch_names=tuple(clutches),
            clutch_capacity_nm=list(clutches.values()),
            sleeve_names=tuple(sleeves),
            sleeve_position_m=list(sleeves.values()),
        )

    def initial_state(self, cm: CompiledModel) -> InitialState:
        """Initial state at the mean operating condition (see ``initial.py``)."""
        from .initial import initial_state

        return initial_state(
            cm,
            engine_body=self.engine.body,
            speed_rad_s=self.initial.speed_rpm * math.pi / 30.0,
            mean_torque_nm=self.engine.mean_torque_nm,
            static_equilibrium=self.initial.static_equilibrium,
            pinned_rad_s={b: rpm * math.pi / 30.0 for b, rpm in self.initial.body_speeds_rpm},
        )


# --- resolution ---------------------------------------------------------------------------------


def _merge(base: Any, top: Any) -> Any:
    if isinstance(base, Mapping) and isinstance(top, Mapping):
        out = dict(base)
        for k, v in top.items():
            out[k] = _merge(base[k], v) if k in base else copy.deepcopy(v)
        return out
    return copy.deepcopy(top)


def _absolutise(raw: dict[str, Any], here: Path) -> None:
    """Make the file paths written in ``raw`` absolute relative to ``here`` (the file's folder)."""
    if isinstance(raw.get("model"), str):
        raw["model"] = str((here / raw["model"]).resolve())
    for section, key in (("tcu", "path"), ("housing", "frf")):
        sec = raw.get(section)
        if isinstance(sec, Mapping) and isinstance(sec.get(key), str):
            sec = dict(sec)
            sec[key] = str((here / sec[key]).resolve())
            raw[section] = sec


def _resolve(path: Path, seen: tuple[Path, ...]) -> tuple[dict[str, Any], dict[str, Any]]:
    """(scenario tree, model overrides) of ``path`` with its bases and own overrides applied."""
    path = path.resolve()
    if path in seen:
        raise ModelError(path, "base", "circular base: " + " -> ".join(str(p) for p in (*seen, path)))
    raw = read_yaml(path)
    if not isinstance(raw, Mapping):
        raise ModelError(path, "<root>", "expected a mapping")
    raw = dict(raw)
    _absolutise(raw, path.parent)
    base_name = raw.pop("base", None)
    own_overrides = raw.pop("overrides", None) or {}
    if not isinstance(own_overrides, Mapping):
        raise ModelError(path, "overrides", "expected a mapping of dotted paths to values")
    model_ovr: dict[str, Any] = {}
    if base_name is not None:
        if not isinstance(base_name, str):
            raise ModelError(path, "base", f"expected a file name, got {base_name!r}")
        base_tree, model_ovr = _resolve(path.parent / base_name, (*seen, path))
        if "model" in raw:  # a new model file drops the base's model overrides
            model_ovr = {}
        raw = _merge(base_tree, raw)
    tree, ovr = _split_and_apply(raw, own_overrides, path, "overrides")
    model_ovr.update(ovr)
    return tree, model_ovr


def _split_and_apply(
    tree: dict[str, Any], overrides: Mapping[str, Any], file: object, prefix: str
) -> tuple[dict[str, Any], dict[str, Any]]:
    model_ovr = {k[len("model.") :]: v for k, v in overrides.items() if str(k).startswith("model.")}
    scn_ovr = {k: v for k, v in overrides.items() if not str(k).startswith("model.")}
    return apply_overrides(tree, scn_ovr, file=file, prefix=prefix), model_ovr


def load_scenario(path: str | Path, overrides: Mapping[str, Any] | None = None, log: list[Asked] | None = None) -> Scenario:
    """Load, resolve and validate a scenario.

    Args:
        path: scenario YAML file.
        overrides: dotted path -> value (e.g. from the command line), applied last; string values
            are parsed as YAML scalars.
        log: receives every scenario key read (``Fields``; the JSON Schema is built from it).

    Raises:
        ModelError: naming the file and key of the first problem found.
    """
    path = Path(path)
    tree, model_ovr = _resolve(path, ())
    if overrides:
        tree, cli_model_ovr = _split_and_apply(tree, overrides, "<overrides>", "")
        model_ovr.update(cli_model_ovr)
    return _build(tree, model_ovr, path, log)


def model_tree_of(path: str | Path, overrides: Mapping[str, Any] | None = None) -> dict[str, Any]:
    """The model mapping of a scenario as :func:`load_scenario` builds its model from it: the model
    file (or inline mapping) with the scenario's and ``overrides``' ``model.`` paths applied."""
    path = Path(path)
    tree, model_ovr = _resolve(path, ())
    if overrides:
        tree, cli_model_ovr = _split_and_apply(tree, overrides, "<overrides>", "")
        model_ovr.update(cli_model_ovr)
    return _model_tree(Fields(tree, path, ""), model_ovr, path)[1]


def _model_tree(f: Fields, model_ovr: dict[str, Any], path: Path) -> tuple[object, Any]:
    """(model file or ``<scenario>#model``, the model mapping with the overrides applied)."""
    raw_model = f.get("model")  # a file path (absolute by now) or an inline mapping
    if isinstance(raw_model, str):
        model_file: object = raw_model
        model_tree = read_yaml(Path(raw_model))
    elif isinstance(raw_model, Mapping):
        model_file, model_tree = f"{path}#model", raw_model
    else:
        raise f.error("model", f"expected a model file path or mapping, got {raw_model!r}")
    if model_ovr:
        model_tree = apply_overrides(model_tree, model_ovr, file=path, prefix="overrides.model")
    return model_file, model_tree


def _build(tree: dict[str, Any], model_ovr: dict[str, Any], path: Path, log: list[Asked] | None = None) -> Scenario:
    f = Fields(tree, path, "", log)
    name = f.string("name")
    description = str(f.get("description", "") or "")
    model_file, model_tree = _model_tree(f, model_ovr, path)
    model = model_from_dict(model_tree, file=str(model_file))

    r = f.sub("run")
    run = RunSettings(
        duration_s=r.number("duration_s", gt=0.0),
        exchange_step_s=r.number("exchange_step_s", 1.0e-3, gt=0.0),
        substep_s=r.number("substep_s", 1.0e-5, gt=0.0),
        output_rate_hz=r.number("output_rate_hz", 20000.0, gt=0.0),
        contact=r.choice("contact", ("exact", "smoothed"), None) if r.get("contact", None) is not None else None,
        sigma_1_m=r.number("sigma_1_m", None, gt=0.0) if r.get("sigma_1_m", None) is not None else None,
        seed=r.integer("seed", 0),
        lockstep_timeout_s=r.number("lockstep_timeout_s", 10.0, gt=0.0),
    )
    r.done()
    try:
        step_counts(run.exchange_step_s, run.substep_s, run.output_rate_hz)
    except ValueError as err:
        key = "run.output_rate_hz" if "output_rate" in str(err) or "samples" in str(err) else "run.exchange_step_s"
        raise ModelError(path, key, str(err)) from err
    if run.n_steps < 1:
        raise ModelError(path, "run.duration_s", f"{run.duration_s:g} s is shorter than one exchange step "
                         f"({run.exchange_step_s:g} s): nothing would be simulated")
    if run.n_steps > MAX_STEPS:
        raise ModelError(path, "run.duration_s", f"{run.duration_s:g} s is {run.n_steps} exchange steps, more "
                         f"than the {MAX_STEPS} a run may have")

    e = f.sub("engine")
    body = e.string("body")
    if body not in model.body_names:
        raise e.error("body", f"unknown body {body!r} (bodies: {', '.join(model.body_names)})")
    harmonics = []
    for i, rh in enumerate(e.sequence("harmonics", [])):
        hf = e.item("harmonics", i, rh)
        harmonics.append(
            EngineHarmonic(
                order=hf.number("order", ge=0.0),
                amplitude_nm=hf.number("amplitude_nm"),
                phase_rad=hf.number("phase_rad", 0.0),
            )
        )
        hf.done()
    ramp = None
    if e.get("ramp", None) is not None:
        rf = e.sub("ramp")
        ramp = EngineRamp(
            start_s=rf.number("start_s", ge=0.0),
            end_s=rf.number("end_s"),
            from_scale=rf.number("from_scale", 0.0),
            to_scale=rf.number("to_scale", 1.0),
        )
        if not ramp.end_s > ramp.start_s:
            raise rf.error("end_s", f"must be > start_s = {ramp.start_s:g}, got {ramp.end_s:g}")
        rf.done()
    engine = EngineSettings(
        body=body, mean_torque_nm=e.number("mean_torque_nm"), harmonics=tuple(harmonics), ramp=ramp
    )
    e.done()

    i_f = f.sub("initial", {})
    initial = InitialSettings(
        speed_rpm=i_f.number("speed_rpm", 0.0),
        static_equilibrium=i_f.boolean("static_equilibrium", True),
        body_speeds_rpm=_body_speeds(i_f),
    )
    i_f.done()

    tcu = _tcu(f.sub("tcu", {"kind": "constant"}), path)

    hf = f.sub("housing", {})
    frf = hf.get("frf", None)
    if frf is not None and not isinstance(frf, str):
        raise hf.error("frf", f"expected a file path, got {frf!r}")
    housing = HousingSettings(
        frf=Path(frf) if frf else None,
        output_rate_hz=hf.number("output_rate_hz", None, gt=0.0) if hf.get("output_rate_hz", None) is not None else None,
    )
    hf.done()

    xf = f.sub("indices", {})
    exclude = xf.sequence("exclude", [])
    for i, name in enumerate(exclude):
        if name not in model.coupling_names:
            raise xf.error(f"exclude[{i}]", f"unknown coupling {name!r} (couplings: {', '.join(model.coupling_names)})")
    indices = IndicesSettings(skip_s=xf.number("skip_s", 0.0, ge=0.0), exclude=tuple(exclude))
    xf.done()
    f.done()
    return Scenario(
        name=name,
        description=description,
        source_path=path,
        model=model,
        run=run,
        engine=engine,
        initial=initial,
        tcu=tcu,
        housing=housing,
        indices=indices,
        resolved=tree,
    )


def _body_speeds(i_f: Fields) -> tuple[tuple[str, float], ...]:
    raw = i_f.get("body_speeds_rpm", {}) or {}
    if not isinstance(raw, Mapping):
        raise i_f.error("body_speeds_rpm", f"expected a mapping body -> rpm, got {raw!r}")
    sub = Fields(raw, i_f.file, i_f.key("body_speeds_rpm"))
    out = tuple((str(k), sub.number(str(k))) for k in raw)
    sub.done()
    return out


def _command(c: Fields) -> TcuInput:
    def named(key: str) -> tuple[tuple[str, ...], list[float]]:
        sub = c.sub(key, {})
        names = tuple(str(k) for k in sub.raw)
        vals = [sub.number(k) for k in names]
        sub.done()
        return names, vals

    cn, cv = named("clutches")
    sn, sv = named("sleeves")
    cmd = TcuInput(
        engine_torque_request_nm=c.number("engine_torque_request_nm", math.nan, finite=False),
        throttle=c.number("throttle", 0.0, ge=0.0, le=1.0),
        brake_pressure_pa=c.number("brake_pressure_pa", 0.0, ge=0.0),
        clutch_names=cn,
        clutch_capacity_nm=cv,
        sleeve_names=sn,
        sleeve_position_m=sv,
    )
    c.done()
    return cmd


def _tcu(t: Fields, scenario_path: Path) -> TcuSettings:
    kind = t.choice("kind", ("constant", "csv", "bag", "external", "controller"))
    command = _command(t.sub("command", {}))
    path = None
    schedule = None
    replay = ReplayOptions()
    if kind in ("csv", "bag"):
        path = Path(t.string("path"))
        if kind == "csv":
            schedule = read_tcu_csv(path)
        replay = ReplayOptions.from_fields(t.sub("replay", {}))
    controller = {k: t.get(k) for k in t.raw if k not in ("kind", "command")} if kind == "controller" else {}
    t.done()
    return TcuSettings(kind=kind, command=command, path=path, schedule=schedule, replay=replay,  # type: ignore[arg-type]
                       controller=controller)


def read_tcu_csv(path: Path) -> TcuSchedule:
    """Read and validate a TCU schedule CSV (see :class:`TcuSchedule`)."""
    try:
        with open(path, newline="", encoding="utf-8") as fh:
            rows = list(csv.reader(fh))
    except OSError as err:
        raise ModelError(path, "<file>", f"cannot read: {err.strerror or err}") from err
    rows = [r for r in rows if r and not r[0].lstrip().startswith("#")]
    if not rows:
        raise ModelError(path, "<header>", "empty schedule (need a header with time_s)")
    header = [h.strip() for h in rows[0]]
    if "time_s" not in header:
        raise ModelError(path, "<header>", f"column 'time_s' is missing (columns: {', '.join(header)})")
    for col in header:
        ok = col == "time_s" or col in _COMMAND_KEYS or (col.startswith(("clutch.", "sleeve.")) and len(col) > 7)
        if not ok:
            raise ModelError(
                path,
                f"column {col!r}",
                "unknown column (known: time_s, " + ", ".join(_COMMAND_KEYS) + ", clutch.<name>, sleeve.<name>)",
            )
    if len(set(header)) != len(header):
        raise ModelError(path, "<header>", "duplicate column names")
    data = np.empty((len(rows) - 1, len(header)))
    for i, r in enumerate(rows[1:]):
        line = i + 2
        if len(r) != len(header):
            raise ModelError(path, f"row {line}", f"expected {len(header)} values, got {len(r)}")
        for j, cell in enumerate(r):
            try:
                v = float(cell)
            except ValueError:
                raise ModelError(path, f"row {line}, column {header[j]!r}", f"not a number: {cell!r}") from None
            if not math.isfinite(v):
                raise ModelError(path, f"row {line}, column {header[j]!r}", f"must be finite, got {cell!r}")
            data[i, j] = v
    if data.shape[0] == 0:
        raise ModelError(path, "row 2", "the schedule has no rows")
    ti = header.index("time_s")
    t = data[:, ti]
    bad = np.nonzero(np.diff(t) <= 0)[0]
    if bad.size:
        line = int(bad[0]) + 3
        raise ModelError(path, f"row {line}, column 'time_s'", f"time must increase strictly ({t[bad[0]]:g} -> {t[bad[0] + 1]:g})")
    cols = tuple(h for h in header if h != "time_s")
    values = np.delete(data, ti, axis=1)
    t.setflags(write=False)
    values.setflags(write=False)
    return TcuSchedule(path=path, time_s=t.copy(), columns=cols, values=values)
