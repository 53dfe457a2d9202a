"""Order-tracked indices: windows of engine cycles placed on the crank angle.

Synthetic series: the crank turns with a constant angular acceleration, theta(t) = w0 t + a t^2 / 2,
so the window boundaries are the roots t_k = (sqrt(w0^2 + 2 a k Delta) - w0) / a of
theta = k Delta (Delta = cycles * 4 pi), and the mean speed over [t_k, t_k+1] is the speed at the
midpoint, w0 + a (t_k + t_k+1) / 2 (a linear function averages to its midpoint value). The mesh
signals are built on those analytic times; the expected values follow from them by hand.

End to end: a short simulated DCT run whose engine speed rises (1300 -> ~1420 rpm in 0.3 s),
checked on invariants of the definition, and the ``indices --order-track`` command line.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from transmission_sim.analysis import AnalysisError, DrivelineSeries, MeshSeries, indices_from_bag, read_mesh_series
from transmission_sim.analysis.order_tracking import bin_windows, crank_angle, order_track, order_track_from_bag
from transmission_sim.cli import main

ROOT = Path(__file__).resolve().parents[2]

W0 = 750.0 * math.pi / 30.0  # 750 rpm (rad/s)
ALPHA = 250.0 * math.pi / 30.0  # 250 rpm/s: 750 -> 1500 rpm in 3 s (rad/s^2)
STEP_S = 1.0e-3
PER_STEP = 10  # 10 kHz mesh samples
DURATION_S = 3.0
CYCLES = 4.0
DELTA = CYCLES * 4.0 * math.pi  # 4 four-stroke cycles of 2 revolutions (rad)
X_B = 5.0e-5
R_B = 0.04
ACC_SLOPE = 1.0e3  # acceleration amplitude c t (m/s^2 per s)
F0, F_SLOPE, V0 = 200.0, 100.0, 0.01


def theta(t):
    return W0 * t + 0.5 * ALPHA * t * t


def boundary(k):
    """Time (s) at which theta = k * DELTA."""
    return (math.sqrt(W0 * W0 + 2.0 * ALPHA * k * DELTA) - W0) / ALPHA


N_WINDOWS = math.floor(theta(DURATION_S) / DELTA)  # 353.4 rad / 50.27 rad -> 7


def sample_times():
    return np.arange(round(DURATION_S / STEP_S) * PER_STEP) * (STEP_S / PER_STEP)


def ramp_series(displacement=None) -> DrivelineSeries:
    """Crank on a constant-acceleration ramp; one mesh (see the module docstring).

    As in a bag: sample i of step k at t_k + i p, the step-rate values at the END of each step."""
    t = sample_times()
    sign = np.where(np.arange(t.size) % 2 == 0, 1.0, -1.0)  # alternating: every sample is a peak
    mesh = MeshSeries(
        name="idler",
        time_s=t,
        displacement_m=np.full(t.size, 2 * X_B) if displacement is None else displacement,
        velocity_m_s=V0 * sign,
        acceleration_m_s2=ACC_SLOPE * t * sign,
        force_n=F0 + F_SLOPE * t,
        half_backlash_m=X_B,
        output_base_radius_m=R_B,
    )
    steps = np.arange(1, round(DURATION_S / STEP_S) + 1) * STEP_S
    n = steps.size
    return DrivelineSeries(
        bag_path=Path("synthetic"),
        skip_s=0.0,
        meshes=(mesh,),
        step_time_s=steps,
        body_names=("crank", "idler_gear"),
        angle_rad=np.stack([theta(steps), np.zeros(n)], axis=1),
        speed_rad_s=np.stack([W0 + ALPHA * steps, np.zeros(n)], axis=1),
        coupling_names=("idler",),
        coupling_torque_nm=np.zeros((n, 1)),
        coupling_loss_power_w=np.ones((n, 1)),
    )


def test_crank_angle_is_exact_for_constant_acceleration() -> None:
    s = ramp_series()
    t = sample_times()  # the first step's samples lie before the first knot (extrapolated)
    th, w = crank_angle(t, s.step_time_s, s.angle_rad[:, 0], s.speed_rad_s[:, 0])
    np.testing.assert_allclose(th, theta(t), rtol=0, atol=1e-9)
    np.testing.assert_allclose(w, W0 + ALPHA * t, rtol=0, atol=1e-9)


def test_window_boundaries_and_mean_speed_on_a_ramp() -> None:
    table = order_track(ramp_series(), "crank", cycles=CYCLES)
    assert N_WINDOWS == 7 and len(table.windows) == N_WINDOWS
    assert table.window_angle_rad == pytest.approx(16 * math.pi)
    for k, w in enumerate(table.windows):
        assert w.index == k
        assert w.start_s == pytest.approx(boundary(k), abs=1e-12)
        assert w.end_s == pytest.approx(boundary(k + 1), abs=1e-12)
        mid_rpm = (W0 + ALPHA * 0.5 * (boundary(k) + boundary(k + 1))) * 30.0 / math.pi
        assert w.engine_speed_mean_rpm == pytest.approx(mid_rpm, rel=1e-12)
        assert w.engine_speed_min_rpm == pytest.approx((W0 + ALPHA * boundary(k)) * 30 / math.pi, rel=1e-12)
        assert w.engine_speed_max_rpm == pytest.approx((W0 + ALPHA * boundary(k + 1)) * 30 / math.pi, rel=1e-12)
        t = sample_times()
        assert w.sample_count == np.count_nonzero((t >= boundary(k)) & (t < boundary(k + 1)))
    assert table.tracked_s == pytest.approx(boundary(N_WINDOWS), abs=1e-12)
    assert table.analysed_s == pytest.approx(DURATION_S)


def test_peak_to_peak_rattle_index_and_force_per_window() -> None:
    p = STEP_S / PER_STEP
    table = order_track(ramp_series(), "crank", cycles=CYCLES)
    for k, w in enumerate(table.windows):
        (m,) = w.meshes
        t0, t1 = boundary(k), boundary(k + 1)
        # +-c t on alternate samples: the last two samples before t1 give +c t and -c t, so
        # p-p = c (t_a + t_b) with both within two sample periods of t1.
        assert abs(m.rel_acceleration_ptp_m_s2 - 2 * ACC_SLOPE * t1) <= 4 * ACC_SLOPE * p
        assert m.rel_acceleration_ptp_rad_s2 == pytest.approx(m.rel_acceleration_ptp_m_s2 / R_B)
        # |F v| = V0 (F0 + k t): RI^2 = mean of V0^2 (F0 + k t)^2 over [t0, t1] (integral / length)
        ri2 = V0**2 * ((F0 + F_SLOPE * t1) ** 3 - (F0 + F_SLOPE * t0) ** 3) / (3 * F_SLOPE * (t1 - t0))
        assert m.rattle_index_w == pytest.approx(math.sqrt(ri2), rel=1e-4)
        assert m.force_mean_n == pytest.approx(F0 + F_SLOPE * 0.5 * (t0 + t1), abs=F_SLOPE * p)
        assert m.power_loss_w == 1.0  # every step reports 1 W
        assert (m.impact_condition, m.impact_count) == ("none", 0)  # on the drive flank throughout


def test_impact_condition_per_window() -> None:
    t = sample_times()
    delta = np.full(t.size, 2 * X_B)  # drive flank
    t1, t2, t3 = boundary(1), boundary(2), boundary(3)
    third = lambda a, b: (t >= a + (b - a) / 3) & (t < a + 2 * (b - a) / 3)  # noqa: E731
    delta[third(t1, t2)] = 0.5 * X_B  # window 1: into the gap, back onto the drive flank
    delta[third(t2, t3)] = -2 * X_B  # window 2: across to the coast flank and back
    table = order_track(ramp_series(delta), "crank", cycles=CYCLES)
    got = [(w.meshes[0].impact_condition, w.meshes[0].drive_impacts, w.meshes[0].coast_impacts)
           for w in table.windows[:4]]
    assert got == [("none", 0, 0), ("single-sided", 1, 0), ("double-sided", 1, 1), ("none", 0, 0)]


def test_speed_bins_of_the_ramp() -> None:
    table = order_track(ramp_series(), "crank", cycles=CYCLES)
    mids = [(W0 + ALPHA * 0.5 * (boundary(k) + boundary(k + 1))) * 30 / math.pi for k in range(N_WINDOWS)]
    bins = bin_windows(table.windows, 100.0)
    expect: dict[int, list[int]] = {}
    for k, rpm in enumerate(mids):
        expect.setdefault(math.floor(rpm / 100.0), []).append(k)
    assert [(b.low_rpm, b.high_rpm, b.window_count) for b in bins] == [
        (100.0 * lo, 100.0 * (lo + 1), len(ks)) for lo, ks in sorted(expect.items())]
    t = sample_times()
    s = ramp_series()
    for b, (_, ks) in zip(bins, sorted(expect.items()), strict=True):
        (m,) = b.meshes
        sel = (t >= boundary(ks[0])) & (t < boundary(ks[-1] + 1))  # the bin's windows are consecutive
        power = s.meshes[0].force_n[sel] * s.meshes[0].velocity_m_s[sel]
        assert m.rattle_index_w == pytest.approx(math.sqrt(np.mean(power**2)), rel=1e-12)
        assert m.rel_acceleration_ptp_m_s2 == max(table.windows[k].meshes[0].rel_acceleration_ptp_m_s2 for k in ks)
        assert m.force_mean_n == pytest.approx(np.mean(s.meshes[0].force_n[sel]), rel=1e-12)
        angle = theta(boundary(ks[-1] + 1)) - theta(boundary(ks[0]))
        span = boundary(ks[-1] + 1) - boundary(ks[0])
        assert b.engine_speed_mean_rpm == pytest.approx(angle / span * 30 / math.pi, rel=1e-12)
    with pytest.raises(AnalysisError, match="bin width"):
        bin_windows(table.windows, 0.0)


def test_refuses_what_cannot_be_order_tracked() -> None:
    s = ramp_series()
    with pytest.raises(AnalysisError, match="cycles per window must be a number > 0, got 0"):
        order_track(s, "crank", cycles=0)
    with pytest.raises(AnalysisError, match="revolutions per engine cycle"):
        order_track(s, "crank", revolutions_per_cycle=-2.0)
    with pytest.raises(AnalysisError, match=r"synthetic: engine body 'flywheel' is not in .*crank, idler_gear"):
        order_track(s, "flywheel")
    # 353 rad of crank angle: 30 cycles (377 rad) do not fit once
    with pytest.raises(AnalysisError, match="synthetic: the retained run .* less than one window"):
        order_track(s, "crank", cycles=30)
    backwards = DrivelineSeries(**{**s.__dict__, "speed_rad_s": -s.speed_rad_s})
    with pytest.raises(AnalysisError, match="turning forward"):
        order_track(backwards, "crank")


def test_json_round_trip() -> None:
    table = order_track(ramp_series(), "crank", cycles=CYCLES)
    doc = json.loads(table.to_json())
    assert doc["engine_body"] == "crank" and len(doc["windows"]) == N_WINDOWS
    assert doc["windows"][0]["meshes"][0]["name"] == "idler"
    assert doc["windows"][3]["start_s"] == pytest.approx(boundary(3))
    assert "acc p-p [m/s^2]" in table.to_text() and "run-up table" in table.to_text()


# --- end to end on a simulated run ---------------------------------------------------------------

SKIP_S = 0.01  # the first retained sample (t = 10 ms) is the first retained step end: theta_0 = angle[0]
RUN_CYCLES = 1.0  # 0.29 s at ~1350 rpm turns the crank ~6.5 revolutions: 3 windows of 2


@pytest.fixture(scope="module")
def dct_bag(tmp_path_factory) -> Path:
    from transmission_sim.model import load_scenario
    from transmission_sim.simulate import simulate

    overrides = {"run.duration_s": 0.3, "indices.skip_s": SKIP_S}
    bag = tmp_path_factory.mktemp("order") / "bag"
    simulate(load_scenario(ROOT / "config" / "scenarios" / "dct_upshift_1_to_4.yaml", overrides=overrides),
             bag, overrides=overrides)
    return bag


def test_windows_of_a_simulated_run(dct_bag: Path) -> None:
    table = order_track_from_bag(dct_bag, cycles=RUN_CYCLES)  # skip and engine body from the bag
    series = read_mesh_series(dct_bag, skip_s=SKIP_S)
    e = series.body_names.index("engine")  # dct_upshift_1_to_4.yaml: engine.body
    assert table.engine_body == "engine" and table.skip_s == SKIP_S
    angle, speed, step_t = series.angle_rad[:, e], series.speed_rad_s[:, e], series.step_time_s
    assert len(table.windows) == math.floor((angle[-1] - angle[0]) / (RUN_CYCLES * 4 * math.pi)) >= 2
    t = series.meshes[0].time_s
    ws = table.windows
    assert ws[0].start_s == t[0]
    assert all(a.end_s == b.start_s for a, b in zip(ws, ws[1:]))  # no gaps, no overlap
    assert ws[-1].end_s <= step_t[-1]
    assert sum(w.sample_count for w in ws) == np.count_nonzero(t < ws[-1].end_s)
    for w in ws:
        inside = speed[(step_t >= w.start_s) & (step_t <= w.end_s)] * 30 / math.pi
        assert inside.min() <= w.engine_speed_mean_rpm <= inside.max()
    whole = indices_from_bag(dct_bag)
    for j, m in enumerate(whole.meshes):  # a window never counts an entry at its first sample
        assert sum(w.meshes[j].impact_count for w in ws) <= m.impact_count


def test_cli_order_track(dct_bag: Path, tmp_path: Path, capsys) -> None:
    assert main(["indices", str(dct_bag), "--order-track", "--cycles", "1", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["cycles_per_window"] == 1.0 and len(doc["windows"]) >= 2 and doc["bins"]
    png = tmp_path / "order.png"
    assert main(["indices", str(dct_bag), "--order-track", "--cycles", "1", "--plot", str(png)]) == 0
    assert "run-up table" in capsys.readouterr().out
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert main(["indices", str(dct_bag), "--order-track", "--cycles", "1", "--plot", str(png)]) == 2
    assert "--plot file already exists" in capsys.readouterr().err
    assert main(["indices", str(dct_bag), "--order-track"]) == 2  # 4 cycles = 8 rev > the run's ~6.5
    assert f"{dct_bag}: the retained run" in capsys.readouterr().err
    assert main(["indices", str(dct_bag), "--cycles", "2"]) == 2
    assert "--cycles and --plot go with --order-track" in capsys.readouterr().err
    assert main(["indices", str(dct_bag), "--order-track", "--cycles", "1", "--clunk"]) == 2
    assert "--order-track does not combine with --shift-events, --clunk or --sound" in capsys.readouterr().err


def test_cli_cycles_must_be_positive(dct_bag: Path, capsys) -> None:
    with pytest.raises(SystemExit) as exit_:
        main(["indices", str(dct_bag), "--order-track", "--cycles", "0"])
    assert exit_.value.code == 2
    assert "argument --cycles: expected a number of engine cycles > 0, got '0'" in capsys.readouterr().err


def test_cli_indices_without_the_flag_is_unchanged(dct_bag: Path, capsys) -> None:
    assert main(["indices", str(dct_bag)]) == 0
    assert capsys.readouterr().out == indices_from_bag(dct_bag).to_text() + "\n"
