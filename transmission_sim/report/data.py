"""Everything a report shows, read from one bag (no scenario or model file needed).

- ``/driveline/state`` through :func:`transmission_sim.analysis.read_mesh_series` (whole run, no
  skip) and :func:`transmission_sim.analysis.indices_from_bag` (the run's ``indices.skip_s``);
- ``/housing/acceleration`` batches: sample i of step k is at ``stamp_k + i * sample_period_s``
  (the same start-aligned convention as the mesh samples), row-major [sample][channel];
- ``/tcu/command``: clutch capacities and sleeve positions at each step stamp;
- event windows (shaded in the time histories):

  1. listed by the run in metadata.yaml ``custom_data[EVENTS_KEY]`` as JSON
     ``[{"name": "1-2 upshift", "start_s": 1.0, "end_s": 1.4}, ...]``, else
  2. found in ``/tcu/command``: the steps at which any clutch capacity or sleeve position
     changes, grouped when they are less than :data:`EVENT_MERGE_S` apart; a window runs from the
     first change to the last change plus one step.

  The manual-transmission scenarios of the vertical slice have neither (constant command), so
  their reports have no windows.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Final

import numpy as np
import numpy.typing as npt

from transmission_sim.analysis import AnalysisError, DrivelineSeries, IndexTable, read_mesh_series
from transmission_sim.analysis.indices import mesh_indices
from transmission_sim.bag import BagError, BagReader
from transmission_sim.report.errors import ReportError

__all__ = [
    "EVENTS_KEY",
    "EVENT_MERGE_S",
    "EventWindow",
    "HousingSeries",
    "RunData",
    "TcuSeries",
    "event_windows_from_tcu",
    "read_run",
]

EVENTS_KEY: Final = "transmission_sim.events"
"""``custom_data`` key of metadata.yaml with the run's event windows (JSON list)."""

EVENT_MERGE_S: Final = 0.05
"""TCU command changes closer than this (s) belong to one event window."""

HOUSING_TOPIC: Final = "/housing/acceleration"
TCU_TOPIC: Final = "/tcu/command"

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True)
class EventWindow:
    """A time window to shade in the time histories (a shift, a tip-in, ...).

    Attributes:
        name: Label drawn on the figure.
        start_s, end_s: Window (s, sim time).
    """

    name: str
    start_s: float
    end_s: float


@dataclass(frozen=True)
class HousingSeries:
    """Housing acceleration of a run.

    Attributes:
        time_s: Sample times (s), shape (n,).
        channel_names: Measurement points and directions, e.g. ``p1_x``.
        acceleration_m_s2: Shape (n, n_channels) (m/s^2).
        sample_period_s: (s).
        frf_set: Name of the FRF set (``synthetic...`` = not measured).
    """

    time_s: FloatArray
    channel_names: tuple[str, ...]
    acceleration_m_s2: FloatArray
    sample_period_s: float
    frf_set: str


@dataclass(frozen=True)
class TcuSeries:
    """TCU command per exchange step (values hold from the stamp to the next one).

    Attributes:
        time_s: Step start stamps (s), shape (n,).
        step_s: Exchange step (s), from the first two stamps (NaN with one message).
        clutch_names, clutch_capacity_nm: Names and shape (n, n_clutches) (N m).
        sleeve_names, sleeve_position_m: Names and shape (n, n_sleeves) (m).
    """

    time_s: FloatArray
    step_s: float
    clutch_names: tuple[str, ...]
    clutch_capacity_nm: FloatArray
    sleeve_names: tuple[str, ...]
    sleeve_position_m: FloatArray


@dataclass(frozen=True)
class RunData:
    """What a report of one bag shows.

    Attributes:
        bag_path: The bag.
        series: ``/driveline/state`` of the whole run (no skip).
        indices: Index table with the skip the report uses.
        housing: Housing acceleration, ``None`` when the bag has no such topic.
        tcu: TCU command, ``None`` when the bag has no such topic.
        events: Event windows (see the module docstring), time order.
        custom_data: metadata.yaml ``custom_data`` (scenario name, overrides, skip).
        topics: ``{topic: (msgtype, count)}``.
        engine: Engine speed and orders (:mod:`.nvh`), ``None`` when the scenario does not load.
        shift_events: The 000 shift events (:mod:`transmission_sim.analysis.shift_events`) of a run
            with a TCU, ``()`` otherwise.
        clunk: The clunk table of a run with events and housing acceleration, else ``None``.
        notes: What could not be read, and why.
    """

    bag_path: Path
    series: DrivelineSeries
    indices: IndexTable
    housing: HousingSeries | None
    tcu: TcuSeries | None
    events: tuple[EventWindow, ...]
    custom_data: dict[str, str]
    topics: dict[str, tuple[str, int]]
    engine: Any = None
    shift_events: tuple[Any, ...] = ()
    clunk: Any = None
    notes: tuple[str, ...] = ()


def _stamp_s(msg: Any) -> float:
    return float(msg.header.stamp.sec) + float(msg.header.stamp.nanosec) * 1e-9


def _read_housing(path: Path, msgs: list[Any]) -> HousingSeries | None:
    if not msgs:
        return None
    names = tuple(msgs[0].channel_names)
    n_ch = len(names)
    times, rows = [], []
    for msg in msgs:
        if tuple(msg.channel_names) != names:
            raise ReportError(f"{path}: {HOUSING_TOPIC} step {msg.step}: channel names differ "
                              f"from step {msgs[0].step}")
        n_s = int(msg.samples_per_step)
        acc = np.asarray(msg.acceleration_m_s2, dtype=np.float64)
        if acc.size != n_s * n_ch:
            raise ReportError(f"{path}: {HOUSING_TOPIC} step {msg.step}: acceleration_m_s2 has "
                              f"{acc.size} values, expected samples_per_step*channels = "
                              f"{n_s}*{n_ch}")
        times.append(_stamp_s(msg) + np.arange(n_s) * float(msg.sample_period_s))
        rows.append(acc.reshape(n_s, n_ch))
    return HousingSeries(
        time_s=np.concatenate(times),
        channel_names=names,
        acceleration_m_s2=np.concatenate(rows, axis=0),
        sample_period_s=float(msgs[0].sample_period_s),
        frf_set=str(msgs[0].frf_set),
    )


def _read_tcu(path: Path, msgs: list[Any]) -> TcuSeries | None:
    if not msgs:
        return None
    clutch_names = tuple(msgs[0].clutch_names)
    sleeve_names = tuple(msgs[0].sleeve_names)
    t, caps, pos = [], [], []
    for msg in msgs:
        if tuple(msg.clutch_names) != clutch_names or tuple(msg.sleeve_names) != sleeve_names:
            raise ReportError(f"{path}: {TCU_TOPIC} step {msg.step}: clutch or sleeve names "
                              f"differ from step {msgs[0].step}")
        t.append(_stamp_s(msg))
        caps.append(np.asarray(msg.clutch_capacity_nm, dtype=np.float64))
        pos.append(np.asarray(msg.sleeve_position_m, dtype=np.float64))
    time_s = np.asarray(t)
    return TcuSeries(
        time_s=time_s,
        step_s=float(time_s[1] - time_s[0]) if time_s.size > 1 else math.nan,
        clutch_names=clutch_names,
        clutch_capacity_nm=np.asarray(caps, dtype=np.float64).reshape(len(t), len(clutch_names)),
        sleeve_names=sleeve_names,
        sleeve_position_m=np.asarray(pos, dtype=np.float64).reshape(len(t), len(sleeve_names)),
    )


def event_windows_from_tcu(tcu: TcuSeries, merge_s: float = EVENT_MERGE_S) -> tuple[EventWindow, ...]:
    """Event windows where clutch capacities or sleeve positions change (module docstring).

    Args:
        tcu: The command series.
        merge_s: Changes closer than this (s) form one window.
    """
    values = np.concatenate([tcu.clutch_capacity_nm, tcu.sleeve_position_m], axis=1)
    names = tcu.clutch_names + tcu.sleeve_names
    if values.shape[0] < 2 or values.shape[1] == 0:
        return ()
    with np.errstate(invalid="ignore"):
        diff = values[1:] != values[:-1]
    diff &= ~(np.isnan(values[1:]) & np.isnan(values[:-1]))
    changed_steps = np.flatnonzero(diff.any(axis=1)) + 1
    if changed_steps.size == 0:
        return ()
    step_s = tcu.step_s if math.isfinite(tcu.step_s) else 0.0
    windows: list[EventWindow] = []
    group = [int(changed_steps[0])]

    def close(g: list[int]) -> None:
        cols = np.flatnonzero(diff[np.asarray(g) - 1].any(axis=0))
        label = ", ".join(names[c] for c in cols)
        windows.append(EventWindow(label, float(tcu.time_s[g[0]]), float(tcu.time_s[g[-1]]) + step_s))

    for k in changed_steps[1:]:
        if tcu.time_s[k] - tcu.time_s[group[-1]] < merge_s:
            group.append(int(k))
        else:
            close(group)
            group = [int(k)]
    close(group)
    return tuple(windows)


def _events_from_metadata(path: Path, custom: dict[str, str]) -> tuple[EventWindow, ...] | None:
    text = custom.get(EVENTS_KEY)
    if text is None:
        return None
    try:
        raw = json.loads(text)
        return tuple(sorted((EventWindow(str(e["name"]), float(e["start_s"]), float(e["end_s"]))
                             for e in raw), key=lambda e: e.start_s))
    except (ValueError, TypeError, KeyError) as err:
        raise ReportError(f"{path}: metadata.yaml custom_data {EVENTS_KEY!r}: expected a JSON list "
                          f"of {{name, start_s, end_s}}: {err}") from err


def read_run(bag_path: Path | str, skip_s: float | None = None) -> RunData:
    """Read what a report of ``bag_path`` shows.

    Args:
        bag_path: rosbag2 directory.
        skip_s: Transient skipped by the indices (s); ``None``: the run's ``indices.skip_s``.

    Raises:
        ReportError: The bag cannot be read or analysed (the message names the bag).
    """
    path = Path(bag_path)
    try:
        series = read_mesh_series(path, skip_s=0.0)
        skipped = read_mesh_series(path, skip_s=skip_s)
        with BagReader(path) as reader:
            topics = reader.topics()
            custom = reader.custom_data
            wanted = [t for t in (HOUSING_TOPIC, TCU_TOPIC) if t in topics]
            msgs: dict[str, list[Any]] = {t: [] for t in (HOUSING_TOPIC, TCU_TOPIC)}
            if wanted:
                for topic, _, msg in reader.messages(wanted):
                    msgs[topic].append(msg)
    except (AnalysisError, BagError) as err:
        raise ReportError(str(err)) from err
    tcu = _read_tcu(path, msgs[TCU_TOPIC])
    events = _events_from_metadata(path, custom)
    if events is None:
        events = event_windows_from_tcu(tcu) if tcu is not None else ()
    housing = _read_housing(path, msgs[HOUSING_TOPIC])
    notes: list[str] = []
    engine, model = _engine(path, custom, series, notes)
    shift, clunk = _shift_and_clunk(path, model, tcu is not None, housing is not None, notes)
    return RunData(
        bag_path=path,
        series=series,
        indices=mesh_indices(skipped),
        housing=housing,
        tcu=tcu,
        events=events,
        custom_data=custom,
        topics=topics,
        engine=engine,
        shift_events=shift,
        clunk=clunk,
        notes=tuple(notes),
    )


def _engine(path: Path, custom: dict[str, str], series: DrivelineSeries, notes: list[str]) -> tuple[Any, Any]:
    """(EngineTrack or None, the run's model or None) from the scenario the bag names."""
    from transmission_sim.analysis.run_scenario import scenario_of_bag
    from transmission_sim.report.nvh import engine_orders, engine_track

    try:
        scenario = scenario_of_bag(path, custom, "the engine speed and orders are read from the scenario")
    except AnalysisError as err:
        notes.append(f"No Campbell diagram or order cuts: {err}")
        return None, None
    track = engine_track(series, str(scenario.engine.body), engine_orders(scenario))
    if track is None:
        notes.append(f"No Campbell diagram or order cuts: engine body {scenario.engine.body!r} is not in the bag.")
        return None, scenario.model
    if not track.orders:
        notes.append("No engine-order lines or order cuts: the scenario has no firing orders (no engine "
                     "harmonics, no firing_torque element).")
    return track, scenario.model


def _shift_and_clunk(path: Path, model: Any, has_tcu: bool, has_housing: bool,
                     notes: list[str]) -> tuple[tuple[Any, ...], Any]:
    """The 000 shift events (a run with a TCU) and the clunk table (with housing acceleration too)."""
    if not has_tcu or model is None:
        return (), None
    from transmission_sim.analysis.clunk import clunk_from_bag, windows_from_events
    from transmission_sim.analysis.shift_events import shift_events_from_bag

    try:
        events = tuple(shift_events_from_bag(path, model))
        if not events or not has_housing:
            return events, None
        return events, clunk_from_bag(path, model, windows=windows_from_events(events))
    except AnalysisError as err:
        notes.append(f"No shift-event or clunk table: {err}")
        return (), None
