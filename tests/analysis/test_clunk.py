"""Seed 000 clunk indices on synthetic housing signals with hand-computed peak-to-peak and RMS."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from transmission_sim.analysis.clunk import (
    EventWindow,
    HousingSeries,
    clunk_from_bag,
    clunk_indices,
    format_table,
    housing_series_from_bag,
    to_json,
    windows_from_events,
)
from transmission_sim.analysis.errors import AnalysisError
from transmission_sim.analysis.shift_events import EventKind, ShiftEvent
from transmission_sim.bag import BagWriter, builders

FS = 10_000.0           # housing samples per second
A = 3.0                 # burst amplitude (m/s^2)
F_HZ = 500.0            # 20 samples per period: sin hits +-1 at n = 5, 15 (mod 20), cos at n = 0, 10
N = 3000                # 0.3 s
CH = ("p1_x", "p1_y", "p1_z")


def burst_series(n0: int = 1000, periods: int = 5) -> HousingSeries:
    """p1_x = A sin, p1_y = A cos over samples n0 .. n0 + 20*periods - 1, zero elsewhere; p1_z = 0."""
    n = np.arange(N)
    on = (n >= n0) & (n < n0 + 20 * periods)
    ph = 2.0 * math.pi * F_HZ * (n - n0) / FS
    acc = np.zeros((N, 3))
    acc[on, 0] = A * np.sin(ph[on])
    acc[on, 1] = A * np.cos(ph[on])
    return HousingSeries(n / FS, CH, acc, "synthetic_test", 1.0 / FS)


def rows_by_channel(rows):
    return {r.channel: r for r in rows}


def test_window_around_a_sine_burst():
    # window 0.095 .. 0.125 s holds samples 950 .. 1250 (301), the burst is samples 1000 .. 1099
    r = rows_by_channel(clunk_indices(burst_series(), [("gear_engagement", 0.095, 0.125, "sync_2")]))
    assert list(r) == ["p1_x", "p1_y", "p1_z", "p1_mag"]
    x, y, z, mag = r["p1_x"], r["p1_y"], r["p1_z"], r["p1_mag"]
    assert x.n_samples == 301 and x.status == "ok" and x.kind == "gear_engagement" and x.element == "sync_2"
    assert x.peak_to_peak_m_s2 == pytest.approx(2 * A)          # +A and -A are sampled
    assert y.peak_to_peak_m_s2 == pytest.approx(2 * A)
    # sum of sin^2 over 5 whole periods = 100 / 2; the other 201 samples are zero
    assert x.rms_m_s2 == pytest.approx(A * math.sqrt(50 / 301))
    assert y.rms_m_s2 == pytest.approx(A * math.sqrt(50 / 301))
    assert (z.peak_to_peak_m_s2, z.rms_m_s2) == (0.0, 0.0)
    # |a| = A during the burst, 0 outside: p2p = A, rms = A sqrt(100 / 301)
    assert mag.peak_to_peak_m_s2 == pytest.approx(A)
    assert mag.rms_m_s2 == pytest.approx(A * math.sqrt(100 / 301))


def test_window_inside_the_burst_gives_the_sine_values():
    r = rows_by_channel(clunk_indices(burst_series(), [EventWindow("torque_zero_crossing", 0.1000, 0.1099)]))
    assert r["p1_x"].n_samples == 100
    assert r["p1_x"].rms_m_s2 == pytest.approx(A / math.sqrt(2.0))
    assert r["p1_x"].peak_to_peak_m_s2 == pytest.approx(2 * A)
    assert r["p1_mag"].rms_m_s2 == pytest.approx(A)
    assert r["p1_mag"].peak_to_peak_m_s2 == pytest.approx(0.0, abs=1e-12)


def test_windows_without_samples_and_beyond_the_record():
    s = burst_series()
    gap = HousingSeries(np.delete(s.time_s, np.s_[1500:2000]), CH, np.delete(s.acceleration_m_s2, np.s_[1500:2000], 0),
                        s.frf_set, s.sample_period_s)
    windows = [("cross_shift", 0.16, 0.19), ("gear_engagement", 0.5, 0.6), ("gear_disengagement", -0.01, 0.02)]
    rows = clunk_indices(gap, windows)  # 0.15 .. 0.1999 s cut out; the record ends at 0.2999 s
    empty = [r for r in rows if r.start_s == 0.16] + [r for r in rows if r.start_s == 0.5]
    assert len(empty) == 8
    assert all(r.n_samples == 0 and r.status == "no samples" and math.isnan(r.rms_m_s2)
               and math.isnan(r.peak_to_peak_m_s2) for r in empty)
    partial = [r for r in rows if r.start_s == -0.01]
    assert all(r.status == "partial" and r.n_samples == 201 for r in partial)
    doc = json.loads(to_json(rows, "synthetic_test"))
    assert doc["frf_set"] == "synthetic_test" and doc["synthetic"] is True
    assert any(r["status"] == "no samples" and r["rms_m_s2"] is None for r in doc["rows"])
    table = format_table(rows, "synthetic_test")
    assert "SYNTHETIC" in table.splitlines()[0] and "no samples" in table


def test_bad_window_is_an_error():
    with pytest.raises(AnalysisError, match="is not a window"):
        clunk_indices(burst_series(), [("x", 0.2, 0.1)])
    with pytest.raises(AnalysisError, match="margins"):
        windows_from_events([], pre_s=-0.1)


def test_windows_from_the_shift_events():
    ev = [
        ShiftEvent(EventKind.GEAR_ENGAGEMENT, 0.300, "sync_2"),
        ShiftEvent(EventKind.ONCOMING_CLUTCH_START, 0.691, "K2", command_time_s=0.691),
        ShiftEvent(EventKind.TORQUE_ZERO_CROSSING, 0.75, "mesh_2", "+"),
        ShiftEvent(EventKind.OFFGOING_CLUTCH_END, 0.880, "K1"),
        ShiftEvent(EventKind.GEAR_DISENGAGEMENT, 1.000, "sync_1"),
        ShiftEvent(EventKind.ONCOMING_CLUTCH_START, 4.000, "K1"),  # no offgoing within 1 s: a point window
    ]
    w = windows_from_events(ev, pre_s=0.01, post_s=0.05)
    got = [(x.kind, x.element, round(x.start_s, 6), round(x.end_s, 6)) for x in w]
    assert got == [
        ("gear_engagement", "sync_2", 0.29, 0.35),
        ("cross_shift", "K1->K2", 0.681, 0.93),          # K2 on at 0.691 .. K1 off at 0.880, + margins
        ("torque_zero_crossing", "mesh_2", 0.74, 0.8),
        ("gear_disengagement", "sync_1", 0.99, 1.05),
        ("oncoming_clutch_start", "K1", 3.99, 4.05),
    ]
    assert w[1].event_s == pytest.approx(0.691) and w[1].command_s == pytest.approx(0.691)
    assert math.isnan(w[0].command_s)
    only = windows_from_events(ev, kinds=("cross_shift",))
    assert [x.kind for x in only] == ["cross_shift"]


# --- from a bag --------------------------------------------------------------------------------


DT = 1.0e-3
SPS = 10  # housing samples per 1 ms step


def test_clunk_table_from_a_bag(tmp_path: Path):
    steps = 200
    s = burst_series(n0=600, periods=5)  # burst 0.060 .. 0.0699 s
    t_cmd = np.arange(steps) * DT
    k1 = np.where(t_cmd < 0.080, 60.0, 0.0)   # offgoing K1: at or below 0.1 N m from the step at 0.080 s
    k2 = np.where(t_cmd < 0.050, 0.0, 60.0)   # oncoming K2: above 0.1 N m from the step at 0.050 s
    bag = tmp_path / "run"
    with BagWriter(bag) as bw:
        for topic in ("/tcu/command", "/driveline/state", "/housing/acceleration"):
            bw.add_topic(topic)
        for k in range(steps):
            stamp = round(k * DT * 1e9)
            bw.write_message("/tcu/command", stamp, builders.tcu_command_msg(k, stamp, clutches={"K1": k1[k],
                                                                                               "K2": k2[k]}))
            end = round((k + 1) * DT * 1e9)  # a state is stamped at the end of its step
            bw.write_message("/driveline/state", end, builders.driveline_state_msg(
                k, end, (k + 1) * DT, ["b"], [0.0], [0.0], ["c"], [0.0], [0.0], [], [], [], DT / SPS, 0,
                [], [], [], []))
            bw.write_message("/housing/acceleration", stamp, builders.housing_acceleration_msg(
                k, stamp, 1.0 / FS, SPS, CH, s.acceleration_m_s2[k * SPS:(k + 1) * SPS], "synthetic_test"))
    series = housing_series_from_bag(bag)
    np.testing.assert_allclose(series.time_s, np.arange(steps * SPS) / FS, atol=1e-12)
    table = clunk_from_bag(bag, model=_NoSynchronizers(), pre_s=0.01, post_s=0.01)
    assert table.frf_set == "synthetic_test"
    r = rows_by_channel(table.rows)
    x = r["p1_x"]
    # cross-shift K2 on at 0.050 s, K1 off at 0.080 s: window 0.040 .. 0.090 s = samples 400 .. 900 (501)
    assert (x.kind, x.element) == ("cross_shift", "K1->K2")
    assert (x.start_s, x.end_s, x.event_s) == (pytest.approx(0.04), pytest.approx(0.09), pytest.approx(0.05))
    assert x.n_samples == 501
    assert x.peak_to_peak_m_s2 == pytest.approx(2 * A)
    assert x.rms_m_s2 == pytest.approx(A * math.sqrt(50 / 501))
    assert r["p1_mag"].rms_m_s2 == pytest.approx(A * math.sqrt(100 / 501))
    assert len(table.rows) == 4


def test_a_bag_without_housing_topic(tmp_path: Path):
    bag = tmp_path / "run"
    with BagWriter(bag) as bw:
        bw.add_topic("/tcu/command")
        bw.write_message("/tcu/command", 0, builders.tcu_command_msg(0, 0))
    with pytest.raises(AnalysisError, match="no /housing/acceleration topic"):
        housing_series_from_bag(bag)


class _NoSynchronizers:
    couplings = ()
