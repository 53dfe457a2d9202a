"""Seed 000 shift events on synthetic series with known event times (and one bag round trip)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from transmission_sim.analysis.errors import AnalysisError
from transmission_sim.analysis.shift_events import (
    EventKind,
    ShiftEvent,
    SyncPath,
    clutch_events,
    engagement_events,
    event_rows,
    find_shift_events,
    format_events,
    shift_events_from_bag,
    sync_paths,
    zero_crossings,
)
from transmission_sim.bag import BagWriter, builders

DT = 1.0e-3
N = 1000
T_CMD = np.arange(N) * DT          # command stamps: start of step k
T_STATE = T_CMD + DT               # state samples: end of step k
SYNC = SyncPath("sync_2", "fork_24", +1, 5.5e-3, "gear2", "si", "mesh_2")


def ramp(t: np.ndarray, t0: float, t1: float, v0: float, v1: float) -> np.ndarray:
    return v0 + (v1 - v0) * np.clip((t - t0) / (t1 - t0), 0.0, 1.0)


# --- clutches ----------------------------------------------------------------------------------


def test_clutch_start_and_end_are_the_threshold_crossings_of_the_command():
    # K2: 0 until 0.300 s, ramp to 60 N m by 0.500 s (0.3 N m per step), held, ramp down to 0 at 0.800 s
    cap = np.minimum(ramp(T_CMD, 0.3, 0.5, 0.0, 60.0), ramp(T_CMD, 0.7, 0.8, 60.0, 0.0))
    ev = clutch_events(T_CMD, cap, "K2", threshold_nm=0.1)
    # first step above 0.1 N m: 0.301 s (0.3 N m); first step at or below 0.1 N m again: 0.800 s (0 N m)
    assert [(e.kind, e.element) for e in ev] == [(EventKind.ONCOMING_CLUTCH_START, "K2"),
                                                 (EventKind.OFFGOING_CLUTCH_END, "K2")]
    assert ev[0].time_s == pytest.approx(0.301)
    assert ev[1].time_s == pytest.approx(0.800)


def test_a_clutch_closed_from_the_start_has_no_start_event():
    ev = clutch_events(T_CMD, ramp(T_CMD, 0.4, 0.6, 85.0, 0.0), "K1")
    assert [e.kind for e in ev] == [EventKind.OFFGOING_CLUTCH_END]
    assert ev[0].time_s == pytest.approx(0.600)


# --- synchronizers -----------------------------------------------------------------------------


def preselection(side: int = +1):
    """Sleeve: 0 -> 3.6 mm by 0.1 s (cone), held to 0.25 s, -> 8.2 mm by 0.30 s (dogs at 5.5 mm
    reached at 0.25 + 0.05 * 1.9/4.6 = 0.27065 s), held, back to 0 from 0.80 s (below 5.5 mm at
    0.80 + 0.05 * 2.7/8.2 = 0.81646 s). Slip 30 -> 0 rad/s by 0.20 s (cone torque 20 N m against it);
    the dogs hit at 0.285 s (150 N m for 2 ms), then 0.5 N m drag."""
    x = np.where(T_CMD < 0.25, ramp(T_CMD, 0.0, 0.1, 0.0, 3.6e-3), ramp(T_CMD, 0.25, 0.30, 3.6e-3, 8.2e-3))
    x = np.where(T_CMD >= 0.8, ramp(T_CMD, 0.8, 0.85, 8.2e-3, 0.0), x)
    slip = ramp(T_STATE, 0.1, 0.2, 30.0, 0.0)
    torque = np.where((T_STATE > 0.1) & (T_STATE <= 0.2), -20.0, 0.0)
    torque = np.where((T_STATE > 0.2845) & (T_STATE < 0.2875), 150.0, np.where(T_STATE > 0.29, 0.5, torque))
    torque = np.where(T_STATE > 0.817, 0.0, torque)
    return side * x, slip, side * torque


def test_engagement_is_the_dog_torque_after_synchronization_not_the_cone_torque():
    x, slip, torque = preselection()
    ev = engagement_events(T_CMD, x, SYNC, T_STATE, torque, slip)
    kinds = [(e.kind, round(e.time_s, 4)) for e in ev]
    # sleeve first at/above 5.5 mm at the step stamped 0.271 s; dog torque first >= 2 N m at the state
    # sample ending at 0.285 s; disengaged at the first step below 5.5 mm, stamp 0.817 s
    assert kinds == [(EventKind.GEAR_ENGAGEMENT, 0.285), (EventKind.GEAR_DISENGAGEMENT, 0.817)]
    assert "150.0 N m" in ev[0].detail and "0.014 s after the sleeve" in ev[0].detail


def test_engagement_on_the_negative_side():
    x, slip, torque = preselection(side=-1)
    path = SyncPath("sync_1", "fork_13", -1, 5.5e-3, "gear1", "ss", "mesh_1")
    ev = engagement_events(T_CMD, x, path, T_STATE, torque, -slip)
    assert [e.kind for e in ev] == [EventKind.GEAR_ENGAGEMENT, EventKind.GEAR_DISENGAGEMENT]
    assert ev[0].time_s == pytest.approx(0.285)
    # the other gear of the same sleeve sees the sleeve on its neutral side: nothing
    assert engagement_events(T_CMD, x, SYNC, T_STATE, torque, slip) == []


def test_engagement_without_dog_torque_falls_back_to_the_sleeve():
    x, slip, _ = preselection()
    ev = engagement_events(T_CMD, x, SYNC, T_STATE, np.zeros(N), slip)
    assert ev[0].kind == EventKind.GEAR_ENGAGEMENT
    assert ev[0].time_s == pytest.approx(0.271)
    assert "no dog torque" in ev[0].detail


def test_a_gear_engaged_from_the_start_has_no_engagement_event():
    ev = engagement_events(T_CMD, np.full(N, 8.2e-3), SYNC, T_STATE, np.full(N, 100.0), np.zeros(N))
    assert ev == []


# --- torque zero crossings ---------------------------------------------------------------------


def test_zero_crossings_of_a_sine_with_hysteresis():
    # 10 sin(2 pi 5 t): zeros at 0.1, 0.2, ... 0.9 s (t = 0 is the start, not a crossing)
    torque = 10.0 * np.sin(2 * math.pi * 5.0 * T_STATE)
    ev = zero_crossings(T_STATE, torque, "mesh_2", hysteresis_nm=2.0)
    assert [e.time_s for e in ev] == pytest.approx([0.1 * i for i in range(1, 10)], abs=1e-5)
    assert [e.detail for e in ev] == ["-", "+"] * 4 + ["-"]
    assert all(e.kind == EventKind.TORQUE_ZERO_CROSSING for e in ev)


def test_chatter_inside_the_band_and_inactive_paths_are_ignored():
    # +-1 N m noise around zero never leaves the +-2 N m band; then +5 -> -5 N m at 0.6 s
    rng = np.random.default_rng(1)
    torque = np.where(T_STATE < 0.5, rng.uniform(-1.0, 1.0, N), np.where(T_STATE < 0.6, 5.0, -5.0))
    ev = zero_crossings(T_STATE, torque, "m")
    assert len(ev) == 1 and ev[0].detail == "-"
    assert 0.599 <= ev[0].time_s <= 0.601
    # same reversal while the path is not engaged (sleeve out between 0.55 and 0.65 s): no event
    active = ~((T_STATE > 0.55) & (T_STATE < 0.65))
    assert zero_crossings(T_STATE, torque, "m", active=active) == []


# --- all together ------------------------------------------------------------------------------


def test_find_shift_events_merges_and_sorts():
    x, slip, sync_torque = preselection()
    cap = ramp(T_CMD, 0.5, 0.6, 0.0, 60.0)
    # mesh_2 carries drag (-3 N m) until the oncoming clutch loads it from 0.52 s (+40 N m)
    mesh = np.where(T_STATE < 0.52, -3.0, 40.0)
    ev = find_shift_events(
        T_CMD, {"K2": cap}, {"fork_24": x}, T_STATE,
        {"sync_2": sync_torque, "mesh_2": mesh}, {"gear2": slip, "si": np.zeros(N)}, [SYNC],
    )
    assert [(e.kind.value, e.element) for e in ev] == [
        ("gear_engagement", "sync_2"),
        ("oncoming_clutch_start", "K2"),
        ("torque_zero_crossing", "mesh_2"),
        ("gear_disengagement", "sync_2"),
    ]
    assert ev[1].time_s == pytest.approx(0.501)
    assert 0.519 <= ev[2].time_s <= 0.520
    # command events they belong to: sleeve at the dogs (step 0.271 s), the K2 start itself, for the
    # reversal the latest command event before it (K2 start), the sleeve leaving the dogs (0.817 s)
    assert [e.command_time_s for e in ev] == pytest.approx([0.271, 0.501, 0.501, 0.817])
    table = format_events(ev)
    assert table.splitlines()[0].split()[:3] == ["time_s", "kind", "element"]
    assert len(table.splitlines()) == 5
    rows = event_rows(ev)
    assert json.loads(json.dumps(rows, allow_nan=False)) == rows
    assert rows[0]["kind"] == "gear_engagement" and rows[0]["delay_s"] == pytest.approx(0.285 - 0.271)
    assert event_rows([ShiftEvent(EventKind.TORQUE_ZERO_CROSSING, 0.1, "m", "+")])[0]["command_time_s"] is None


def test_sync_paths_of_the_seed_000_model():
    from transmission_sim.model import load_model

    model = load_model(Path(__file__).parents[2] / "config/models/dct_7speed.yaml")
    paths = {p.name: p for p in sync_paths(model)}
    assert set(paths) == {"sync_1", "sync_2", "sync_3", "sync_4"}
    assert (paths["sync_1"].sleeve, paths["sync_1"].side, paths["sync_1"].mesh) == ("fork_13", -1, "mesh_1")
    assert (paths["sync_4"].sleeve, paths["sync_4"].side, paths["sync_4"].mesh) == ("fork_24", -1, "mesh_4")
    assert paths["sync_2"].gear == "gear2" and paths["sync_2"].shaft == "si"
    # odd gears on PS1 behind K1 (spline_k1), even gears on PS2 behind K2 (000 Figure 1)
    assert {n: p.clutch for n, p in paths.items()} == {"sync_1": "K1", "sync_3": "K1", "sync_2": "K2", "sync_4": "K2"}


def test_zero_crossings_say_whether_the_path_clutch_was_closed():
    # mesh_2 reverses twice: at 0.2 s with K2 open (preselected path rattling: -3 -> +3 N m) and at
    # 0.52 s with K2 loading it (ramp from 0.5 s); its crossings carry "K2 open" / "K2 closed"
    x, slip, sync_torque = preselection()
    path = SyncPath("sync_2", "fork_24", +1, 5.5e-3, "gear2", "si", "mesh_2", "K2")
    cap = ramp(T_CMD, 0.5, 0.6, 0.0, 60.0)
    mesh = np.where(T_STATE < 0.4, 3.0, np.where(T_STATE < 0.52, -3.0, 40.0))
    ev = find_shift_events(T_CMD, {"K2": cap}, {"fork_24": x}, T_STATE, {"sync_2": sync_torque, "mesh_2": mesh},
                           {"gear2": slip, "si": np.zeros(N)}, [path])
    zc = [e for e in ev if e.kind == EventKind.TORQUE_ZERO_CROSSING]
    # engaged from 0.271 s (first sample +3 N m); the zeros, linear between samples: 0.399 s +
    # 1 ms * 3/6 and 0.519 s + 1 ms * 3/43; K2 command then 0 and 11.4 N m
    assert [e.detail for e in zc] == ["- K2 open", "+ K2 closed"]
    assert [e.time_s for e in zc] == pytest.approx([0.3995, 0.519 + 1e-3 * 3.0 / 43.0], abs=1e-9)


# --- from a bag --------------------------------------------------------------------------------


def test_shift_events_from_a_bag(tmp_path: Path):
    x, slip, sync_torque = preselection()
    cap = ramp(T_CMD, 0.5, 0.6, 0.0, 60.0)
    bag = tmp_path / "run"
    with BagWriter(bag) as bw:
        bw.add_topic("/tcu/command")
        bw.add_topic("/driveline/state")
        for k in range(N):
            stamp = round(k * DT * 1e9)
            bw.write_message("/tcu/command", stamp, builders.tcu_command_msg(
                k, stamp, clutches={"K2": cap[k]}, sleeves={"fork_24": x[k]}))
            end = round((k + 1) * DT * 1e9)  # a state is stamped at the end of its step
            bw.write_message("/driveline/state", end, builders.driveline_state_msg(
                k, end, (k + 1) * DT, ["gear2", "si"], [0.0, 0.0], [slip[k], 0.0],
                ["sync_2"], [sync_torque[k]], [0.0], [], [], [], DT, 0, [], [], [], []))
    ev = shift_events_from_bag(bag, model=_Model())
    assert [(e.kind.value, round(e.time_s, 4)) for e in ev] == [
        ("gear_engagement", 0.285), ("oncoming_clutch_start", 0.501), ("gear_disengagement", 0.817)]
    with pytest.raises(AnalysisError, match="names no scenario"):
        shift_events_from_bag(bag)


class _Model:
    """Stand-in ModelDescription: the one synchronizer of the synthetic bag."""

    @property
    def couplings(self):
        from transmission_sim.model.elements import Synchronizer

        return (Synchronizer(
            name="sync_2", gear="gear2", shaft="si", sleeve="fork_24", side=1, cone_position_m=3.5e-3,
            dog_position_m=5.5e-3, travel_m=8.5e-3, friction=0.1, cone_radius_m=0.04, cone_half_angle_rad=0.11,
            axial_force_n=600.0, dog_teeth=30, dog_half_clearance_rad=5e-3, dog_stiffness_nm_rad=3e5),)
