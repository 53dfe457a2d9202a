"""Gear-shift events of seed 000 found in a recorded run (``/driveline/state`` + ``/tcu/command``).

000 ("Experimental data analysis: gearshift events producing the main acceleration peaks") names
five events that produce the clunk peaks of the housing acceleration; each is found here from the
step-rate series of a bag:

======================  ==========================================================================
kind                    rule (defaults in brackets)
======================  ==========================================================================
gear_engagement         the sleeve command has reached the dogs (``side * x >= dog_position_m``)
                        and, once the gear and its shaft have been synchronized (slip sign change
                        or ``|slip| <= slip_tol_rad_s`` [1 rad/s]), the synchronizer torque first
                        reaches ``dog_threshold_nm`` [2 N m]: the dog contact force rises. Time =
                        the end of that step. If the dogs never carry that torque, the time the
                        sleeve command reached the dogs (detail says so).
gear_disengagement      the sleeve command drops back below the dogs (the kernel pulls the dogs
                        out at the start of that step). Time = start of that step.
oncoming_clutch_start   a clutch capacity command rises from ``<= capacity_threshold_nm`` [0.1 N m]
                        to above it (cross-shift: the oncoming clutch starts to load its shaft).
                        Time = start of the first step above.
offgoing_clutch_end     a clutch capacity command falls to ``<= capacity_threshold_nm`` (the
                        offgoing clutch ends). Time = start of the first step at or below.
torque_zero_crossing    the torque of an engaged path (the gear mesh of a gear whose dogs are in,
                        plus any ``extra_paths`` coupling) changes sign: it crosses from below
                        ``-hysteresis_nm`` to above ``+hysteresis_nm`` [2 N m] or back while the
                        path stays engaged (the backlash is traversed: 000 "kiss/touch point").
                        Time = the last zero crossing before the far threshold, linearly
                        interpolated between steps; detail ``+`` (negative -> positive) or ``-``,
                        then the path's clutch and whether its capacity command was above the
                        threshold then (``K2 closed``: a loaded path, the 000 cross-shift
                        loading / unloading) or not (``K2 open``: an unloaded, preselected or
                        just released path rattling in its clearances, driven by drag / output).
======================  ==========================================================================

Time bases: a ``/tcu/command`` of step k is held during step k (stamp ``t_k``); a
``/driveline/state`` of step k is the state at the END of step k (``time_s = t_k + dt``). The
commanded sleeve position that applies to state sample k is the command of step k.

All functions are pure numpy over arrays; :func:`shift_events_from_bag` reads a bag and the model
(for the synchronizers' sleeves, sides and dog positions and the idle-gear meshes).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from enum import Enum
from pathlib import Path
from typing import Any, Final

import numpy as np
import numpy.typing as npt

from transmission_sim.analysis.errors import AnalysisError
from transmission_sim.analysis.run_scenario import scenario_of_bag
from transmission_sim.bag import BagError, BagReader

__all__ = [
    "CMD_TOPIC",
    "EventKind",
    "ShiftEvent",
    "SyncPath",
    "clutch_events",
    "engagement_events",
    "event_rows",
    "find_shift_events",
    "format_events",
    "shift_events_from_bag",
    "sync_paths",
    "zero_crossings",
]

CMD_TOPIC: Final = "/tcu/command"
STATE_TOPIC: Final = "/driveline/state"

FloatArray = npt.NDArray[np.float64]


class EventKind(str, Enum):
    """The five event kinds of 000."""

    GEAR_ENGAGEMENT = "gear_engagement"
    GEAR_DISENGAGEMENT = "gear_disengagement"
    ONCOMING_CLUTCH_START = "oncoming_clutch_start"
    OFFGOING_CLUTCH_END = "offgoing_clutch_end"
    TORQUE_ZERO_CROSSING = "torque_zero_crossing"


@dataclass(frozen=True)
class ShiftEvent:
    """One event: its kind, time (s) and the element (synchronizer, clutch or coupling name).

    ``command_time_s`` is the stamp (s) of the TCU command event it belongs to: the capacity
    crossing itself (clutch events), the step whose sleeve command reached / left the dogs (gear
    events), the latest clutch or sleeve command event at or before it (zero crossings); NaN if
    there is none.
    """

    kind: EventKind
    time_s: float
    element: str
    detail: str = ""
    command_time_s: float = math.nan


@dataclass(frozen=True)
class SyncPath:
    """What the finder needs of one synchronizer (model file ``synchronizer`` element).

    Attributes:
        name: Synchronizer coupling name (its coupling torque is cone + dog torque, gear -> shaft).
        sleeve: Sleeve (fork) name in ``/tcu/command``.
        side: +1 or -1, the sign of the sleeve position that engages this gear.
        dog_position_m: Sleeve travel at which the dogs engage (m).
        gear, shaft: Body names of the idle gear and its shaft (for the slip).
        mesh: Gear mesh of the idle gear (its engaged path), or None.
        clutch: Commanded friction clutch that drives the mesh's other body (the primary shaft)
            through stiff links (shafts, torsional backlash / splines), or None.
    """

    name: str
    sleeve: str
    side: int
    dog_position_m: float
    gear: str
    shaft: str
    mesh: str | None = None
    clutch: str | None = None


def _path_clutch(model: Any, mesh: Any, gear: str) -> str | None:
    """The ``command: clutch`` friction clutch reached from the mesh's non-idle body through
    shafts and torsional backlash (splines) only, breadth first; None if there is none."""
    from transmission_sim.model.elements import FrictionClutch, Shaft, TorsionalBacklash

    links = [c for c in model.couplings if isinstance(c, (Shaft, TorsionalBacklash))]
    clutches = [c for c in model.couplings if isinstance(c, FrictionClutch) and c.command == "clutch"]
    start = mesh.body_a if mesh.body_b == gear else mesh.body_b
    seen, todo = {start}, [start]
    while todo:
        body = todo.pop(0)
        for c in clutches:
            if body in (c.body_a, c.body_b):
                return str(c.name)
        for c in links:
            if body in (c.body_a, c.body_b):
                other = c.body_b if c.body_a == body else c.body_a
                if other not in seen:
                    seen.add(other)
                    todo.append(other)
    return None


def sync_paths(model: Any) -> tuple[SyncPath, ...]:
    """The :class:`SyncPath` of every synchronizer of a ``ModelDescription`` (model order)."""
    from transmission_sim.model.elements import GearMesh, Synchronizer

    out = []
    for c in model.couplings:
        if isinstance(c, Synchronizer):
            mesh = next((m for m in model.couplings if isinstance(m, GearMesh) and c.gear in (m.body_a, m.body_b)),
                        None)
            clutch = _path_clutch(model, mesh, c.gear) if mesh is not None else None
            out.append(SyncPath(c.name, c.sleeve, c.side, c.dog_position_m, c.gear, c.shaft,
                                mesh.name if mesh is not None else None, clutch))
    return tuple(out)


# --- array-level finders ------------------------------------------------------------------------


def _edges(mask: npt.NDArray[np.bool_]) -> tuple[npt.NDArray[np.int64], npt.NDArray[np.int64]]:
    """(rise, fall): indices i where mask[i] becomes True / False (i >= 1; mask[0] is no edge)."""
    d = np.diff(mask.astype(np.int8))
    return np.nonzero(d > 0)[0] + 1, np.nonzero(d < 0)[0] + 1


def clutch_events(time_s: FloatArray, capacity_nm: FloatArray, element: str,
                  threshold_nm: float = 0.1) -> list[ShiftEvent]:
    """Starts and ends of one clutch's capacity command (rules in the module docstring)."""
    t = np.asarray(time_s, dtype=np.float64)
    on = np.asarray(capacity_nm, dtype=np.float64) > threshold_nm
    rise, fall = _edges(on)
    return sorted(
        [ShiftEvent(EventKind.ONCOMING_CLUTCH_START, float(t[i]), element, "", float(t[i])) for i in rise]
        + [ShiftEvent(EventKind.OFFGOING_CLUTCH_END, float(t[i]), element, "", float(t[i])) for i in fall],
        key=lambda e: e.time_s,
    )


def engagement_events(
    cmd_time_s: FloatArray,
    sleeve_m: FloatArray,
    path: SyncPath,
    state_time_s: FloatArray,
    sync_torque_nm: FloatArray,
    slip_rad_s: FloatArray,
    dog_threshold_nm: float = 2.0,
    slip_tol_rad_s: float = 1.0,
) -> list[ShiftEvent]:
    """Engagements and disengagements of one synchronizer (rules in the module docstring).

    Args:
        cmd_time_s, sleeve_m: Command stamps (s) and sleeve positions (m), one per step.
        path: The synchronizer.
        state_time_s: End-of-step times (s) of the state samples.
        sync_torque_nm: Synchronizer coupling torque per state sample (N m).
        slip_rad_s: omega_gear - omega_shaft per state sample (rad/s).
    """
    tc = np.asarray(cmd_time_s, dtype=np.float64)
    ts = np.asarray(state_time_s, dtype=np.float64)
    dogs_cmd = path.side * np.asarray(sleeve_m, dtype=np.float64) >= path.dog_position_m
    events: list[ShiftEvent] = []
    _, fall = _edges(dogs_cmd)
    for i in fall:
        events.append(ShiftEvent(EventKind.GEAR_DISENGAGEMENT, float(tc[i]), path.name, "", float(tc[i])))
    if ts.size == 0:
        return events
    # command that applies to each state sample: the last one stamped before the sample's end time
    k = np.clip(np.searchsorted(tc, ts, side="left") - 1, 0, len(tc) - 1)
    dogs = dogs_cmd[k]
    torque = np.abs(np.asarray(sync_torque_nm, dtype=np.float64))
    slip = np.asarray(slip_rad_s, dtype=np.float64)
    s_rise, s_fall = _edges(dogs)  # engaged from the first sample: no engagement event
    for i0 in s_rise:
        i1 = next((int(f) for f in s_fall if f > i0), len(ts))
        seg_slip = slip[i0:i1]
        # synchronized: |slip| small, or the slip changed sign (the cone released in between)
        synced = (np.abs(seg_slip) <= slip_tol_rad_s) | (np.sign(seg_slip) != np.sign(seg_slip[0]))
        j_sync = int(np.argmax(synced)) if synced.any() else None
        hit = None
        if j_sync is not None:
            over = np.nonzero(torque[i0 + j_sync:i1] >= dog_threshold_nm)[0]
            hit = i0 + j_sync + int(over[0]) if over.size else None
        t_cmd = float(tc[k[i0]])
        if hit is not None:
            events.append(ShiftEvent(EventKind.GEAR_ENGAGEMENT, float(ts[hit]), path.name,
                                     f"dog torque {torque[hit]:.1f} N m, {ts[hit] - t_cmd:.3f} s after the sleeve",
                                     t_cmd))
        else:
            events.append(ShiftEvent(EventKind.GEAR_ENGAGEMENT, t_cmd, path.name,
                                     "sleeve at the dogs (no dog torque above the threshold)", t_cmd))
    return sorted(events, key=lambda e: e.time_s)


def zero_crossings(time_s: FloatArray, torque_nm: FloatArray, element: str, hysteresis_nm: float = 2.0,
                   active: npt.NDArray[np.bool_] | None = None) -> list[ShiftEvent]:
    """Sign changes of ``torque_nm`` through the band +-``hysteresis_nm`` while ``active``."""
    t = np.asarray(time_s, dtype=np.float64)
    x = np.asarray(torque_nm, dtype=np.float64)
    act = np.ones(x.shape, dtype=bool) if active is None else np.asarray(active, dtype=bool)
    events: list[ShiftEvent] = []
    state = 0          # +1 above +h, -1 below -h, 0 unknown (start or after an inactive sample)
    last_zero = None   # index i: the last sign change x[i-1] -> x[i] since the band was left
    for i in range(len(x)):
        if not act[i]:
            state, last_zero = 0, None
            continue
        if i > 0 and act[i - 1] and np.sign(x[i]) != np.sign(x[i - 1]):
            last_zero = i
        side = 1 if x[i] > hysteresis_nm else (-1 if x[i] < -hysteresis_nm else 0)
        if side == 0:
            continue
        if state != 0 and side != state and last_zero is not None:
            j = last_zero
            x0, x1 = x[j - 1], x[j]
            tz = t[j - 1] + (t[j] - t[j - 1]) * (x0 / (x0 - x1)) if x1 != x0 else t[j]
            events.append(ShiftEvent(EventKind.TORQUE_ZERO_CROSSING, float(tz), element, "+" if side > 0 else "-"))
        state, last_zero = side, None
    return events


def find_shift_events(
    cmd_time_s: FloatArray,
    capacities: Mapping[str, FloatArray],
    sleeves: Mapping[str, FloatArray],
    state_time_s: FloatArray,
    torques: Mapping[str, FloatArray],
    speeds: Mapping[str, FloatArray],
    paths: Sequence[SyncPath],
    extra_paths: Sequence[str] = (),
    capacity_threshold_nm: float = 0.1,
    dog_threshold_nm: float = 2.0,
    hysteresis_nm: float = 2.0,
    slip_tol_rad_s: float = 1.0,
) -> list[ShiftEvent]:
    """All five event kinds, sorted by time.

    Args:
        cmd_time_s: ``/tcu/command`` stamps (s). capacities, sleeves: per clutch / sleeve name, one
            value per command (N m, m).
        state_time_s: ``/driveline/state`` end-of-step times (s). torques: coupling torque per
            coupling name (N m); speeds: body speed per body name (rad/s), one value per state.
        paths: The synchronizers (:func:`sync_paths`); their gear meshes are the engaged paths
            watched for torque zero crossings while the dogs are in.
        extra_paths: Couplings watched for zero crossings all the time (e.g. final-drive meshes).
    """
    events: list[ShiftEvent] = []
    for name, cap in capacities.items():
        events += clutch_events(cmd_time_s, cap, name, capacity_threshold_nm)
    tc = np.asarray(cmd_time_s, dtype=np.float64)
    ts = np.asarray(state_time_s, dtype=np.float64)
    k = np.clip(np.searchsorted(tc, ts, side="left") - 1, 0, max(len(tc) - 1, 0))
    for p in paths:
        if p.sleeve not in sleeves:
            continue
        sleeve = np.asarray(sleeves[p.sleeve], dtype=np.float64)
        slip = np.asarray(speeds[p.gear], dtype=np.float64) - np.asarray(speeds[p.shaft], dtype=np.float64)
        events += engagement_events(tc, sleeve, p, ts, torques[p.name], slip, dog_threshold_nm, slip_tol_rad_s)
        if p.mesh is not None and p.mesh in torques and len(tc):
            engaged = p.side * sleeve[k] >= p.dog_position_m
            crossings = zero_crossings(ts, torques[p.mesh], p.mesh, hysteresis_nm, engaged)
            if p.clutch is not None and p.clutch in capacities:
                cap = np.asarray(capacities[p.clutch], dtype=np.float64)
                # command held during the step in which the crossing lies
                kz = np.clip(np.searchsorted(tc, [e.time_s for e in crossings], side="right") - 1, 0, len(tc) - 1)
                state = ["closed" if cap[j] > capacity_threshold_nm else "open" for j in kz]
                crossings = [ShiftEvent(e.kind, e.time_s, e.element, f"{e.detail} {p.clutch} {st}")
                             for e, st in zip(crossings, state)]
            events += crossings
    for name in extra_paths:
        events += zero_crossings(ts, torques[name], name, hysteresis_nm)
    # a zero crossing belongs to the latest clutch / sleeve command event at or before it
    commands = np.sort([e.command_time_s for e in events if e.kind != EventKind.TORQUE_ZERO_CROSSING])
    out = []
    for e in events:
        if e.kind == EventKind.TORQUE_ZERO_CROSSING:
            i = int(np.searchsorted(commands, e.time_s, side="right")) - 1
            e = ShiftEvent(e.kind, e.time_s, e.element, e.detail, float(commands[i]) if i >= 0 else math.nan)
        out.append(e)
    return sorted(out, key=lambda e: (e.time_s, e.kind.value, e.element))


# --- bag ----------------------------------------------------------------------------------------


def _model_of_bag(path: Path, custom: Mapping[str, str]) -> Any:
    return scenario_of_bag(path, custom, "no model given").model


def shift_events_from_bag(bag_path: Path | str, model: Any = None, **thresholds: Any) -> list[ShiftEvent]:
    """Read ``/tcu/command`` and ``/driveline/state`` of a bag and find the events.

    Args:
        bag_path: rosbag2 directory.
        model: ``ModelDescription`` of the run; default: the scenario named in the bag's metadata.
        thresholds: keyword arguments of :func:`find_shift_events` (``extra_paths``,
            ``capacity_threshold_nm``, ``dog_threshold_nm``, ``hysteresis_nm``, ``slip_tol_rad_s``).

    Raises:
        AnalysisError: unreadable bag, a topic missing, names changing between messages.
    """
    path = Path(bag_path)
    try:
        with BagReader(path) as reader:
            custom = reader.custom_data
            topics = reader.topics()
            for topic in (CMD_TOPIC, STATE_TOPIC):
                if topic not in topics:
                    raise AnalysisError(f"{path}: no {topic} topic (topics: {', '.join(topics)})")
            cmds = [m for _, _, m in reader.messages([CMD_TOPIC])]
            states = [m for _, _, m in reader.messages([STATE_TOPIC])]
    except BagError as err:
        raise AnalysisError(str(err)) from err
    if not cmds or not states:
        raise AnalysisError(f"{path}: {CMD_TOPIC} or {STATE_TOPIC} holds no message")
    if model is None:
        model = _model_of_bag(path, custom)
    cmds.sort(key=lambda m: m.step)
    states.sort(key=lambda m: m.step)
    tc = np.array([m.header.stamp.sec + m.header.stamp.nanosec * 1e-9 for m in cmds])

    def named(field: str, values: str) -> dict[str, FloatArray]:
        out: dict[str, list[float]] = {}
        for i, m in enumerate(cmds):
            for n, v in zip(getattr(m, field), getattr(m, values)):
                out.setdefault(n, [np.nan] * len(cmds))[i] = float(v)
        return {n: np.array(v) for n, v in out.items()}

    capacities = named("clutch_names", "clutch_capacity_nm")
    sleeves = named("sleeve_names", "sleeve_position_m")
    first = states[0]
    bodies, couplings = tuple(first.body_names), tuple(first.coupling_names)
    for m in states:
        if tuple(m.body_names) != bodies or tuple(m.coupling_names) != couplings:
            raise AnalysisError(f"{path}: {STATE_TOPIC} step {m.step}: body or coupling names differ from step "
                                f"{first.step}")
    ts = np.array([m.time_s for m in states])
    w = np.array([m.speed_rad_s for m in states], dtype=np.float64).reshape(len(states), len(bodies))
    tq = np.array([m.coupling_torque_nm for m in states], dtype=np.float64).reshape(len(states), len(couplings))
    return find_shift_events(
        tc, capacities, sleeves, ts,
        {n: tq[:, j] for j, n in enumerate(couplings)},
        {n: w[:, j] for j, n in enumerate(bodies)},
        sync_paths(model), **thresholds,
    )


def format_events(events: Sequence[ShiftEvent]) -> str:
    """A plain-text table, one event per line: time, kind, element, the stamp of the TCU command
    event it belongs to and the delay from it (ms), detail."""
    lines = [f"{'time_s':>8}  {'kind':<22}  {'element':<10}  {'cmd_s':>8}  {'delay_ms':>8}  detail"]
    for e in events:
        cmd = "-" if math.isnan(e.command_time_s) else f"{e.command_time_s:.4f}"
        delay = "-" if math.isnan(e.command_time_s) else f"{1e3 * (e.time_s - e.command_time_s):.1f}"
        lines.append(f"{e.time_s:8.4f}  {e.kind.value:<22}  {e.element:<10}  {cmd:>8}  {delay:>8}  {e.detail}")
    return "\n".join(lines)


def event_rows(events: Sequence[ShiftEvent]) -> list[dict[str, Any]]:
    """Plain dicts for JSON, one per event (SI units in the keys; no command event: None)."""
    rows = []
    for e in events:
        has_cmd = not math.isnan(e.command_time_s)
        rows.append({
            "time_s": e.time_s,
            "kind": e.kind.value,
            "element": e.element,
            "command_time_s": e.command_time_s if has_cmd else None,
            "delay_s": e.time_s - e.command_time_s if has_cmd else None,
            "detail": e.detail,
        })
    return rows
