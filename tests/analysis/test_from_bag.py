"""Series and indices read back from a bag written with the bag builders."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from transmission_sim.analysis import AnalysisError, indices_from_bag, read_mesh_series
from transmission_sim.bag import BagWriter, builders

X_B = 5.0e-5
STEP_S = 1.0e-3
N_PER_STEP = 20  # 20 kHz samples in 1 ms steps
N_STEPS = 100  # 0.1 s = 5 periods of 50 Hz
F_HZ = 50.0
R_B = (0.05, 0.04)


def sample_times() -> np.ndarray:
    # Start-aligned: step k (stamp k*STEP_S) holds t = (k*N + i) * dt, i = 0..N-1.
    dt = STEP_S / N_PER_STEP
    return np.arange(N_STEPS * N_PER_STEP) * dt


@pytest.fixture
def run_bag(tmp_path: Path) -> Path:
    """Two meshes: 'headset' stays on the drive flank, 'overdrive' rattles double-sided."""
    t = sample_times()
    w = 2 * np.pi * F_HZ
    delta = np.stack([X_B + 3e-5 + 1e-5 * np.sin(w * t), 2 * X_B * np.sin(w * t)], axis=1)
    vel = np.stack([1e-5 * w * np.cos(w * t), 2 * X_B * w * np.cos(w * t)], axis=1)
    acc = -(w**2) * delta + np.array([[(X_B + 3e-5) * w**2, 0.0]])
    force = np.stack([1e8 * (delta[:, 0] - X_B), np.zeros_like(t)], axis=1)
    path = tmp_path / "run"
    with BagWriter(path) as bw:
        bw.add_topic("/driveline/state")
        for k in range(N_STEPS):
            rows = slice(k * N_PER_STEP, (k + 1) * N_PER_STEP)
            msg = builders.driveline_state_msg(  # stamped at the end of the step, as the simulator does
                k, round((k + 1) * STEP_S * 1e9), (k + 1) * STEP_S,
                ["input", "counter", "od"], [0.0, 0.0, 0.0], [100.0, 60.0 + k, 80.0],
                ["headset", "drag", "overdrive"], [10.0, 1.0, 0.0], [2.0, 0.5 + 0.01 * k, 0.0],
                ["headset", "overdrive"], [X_B, X_B], list(R_B),
                STEP_S / N_PER_STEP, N_PER_STEP,
                delta[rows], vel[rows], acc[rows], force[rows],
            )
            bw.write_message("/driveline/state", round((k + 1) * STEP_S * 1e9), msg)
    return path


def test_series_round_trip(run_bag: Path) -> None:
    s = read_mesh_series(run_bag)
    assert [m.name for m in s.meshes] == ["headset", "overdrive"]
    od = s.mesh("overdrive")
    np.testing.assert_allclose(od.time_s, sample_times(), rtol=0, atol=1e-12)
    np.testing.assert_array_equal(
        od.displacement_m, 2 * X_B * np.sin(2 * np.pi * F_HZ * sample_times())
    )
    assert od.half_backlash_m == X_B and od.output_base_radius_m == R_B[1]
    assert s.speed_rad_s.shape == (N_STEPS, 3)
    assert s.speed_rad_s[5, 1] == 65.0
    assert s.coupling_torque_nm.shape == (N_STEPS, 3)
    np.testing.assert_allclose(s.step_time_s, (np.arange(N_STEPS) + 1) * STEP_S)
    with pytest.raises(AnalysisError, match="no mesh 'nope'"):
        s.mesh("nope")


def test_skip_drops_transient(run_bag: Path) -> None:
    # Samples at n * 50 us: t >= 50.1 ms keeps n = 1002 .. 1999; steps end at (k + 1) ms.
    s = read_mesh_series(run_bag, skip_s=0.0501)
    t = s.mesh("headset").time_s
    assert t[0] == pytest.approx(0.0501) and t.size == 998
    assert s.step_time_s[0] == pytest.approx(0.051) and s.step_time_s.size == 50
    with pytest.raises(AnalysisError, match="nothing left"):
        read_mesh_series(run_bag, skip_s=1.0)


def test_indices_from_bag(run_bag: Path) -> None:
    table = indices_from_bag(run_bag)
    hs, od = table.meshes
    assert (hs.impact_condition, hs.impact_count) == ("none", 0)
    assert od.impact_condition == "double-sided"
    # 5 periods of 2 x_b sin starting just after t=0 in the gap: 5 drive + 5 coast entries.
    assert (od.drive_impacts, od.coast_impacts) == (5, 5)
    assert hs.force_mean_n == pytest.approx(1e8 * 3e-5, rel=1e-9)
    assert hs.force_max_n == pytest.approx(1e8 * 4e-5, rel=1e-6)
    w = 2 * np.pi * F_HZ
    assert od.rel_acceleration_ptp_m_s2 == pytest.approx(2 * 2 * X_B * w**2, rel=1e-3)
    assert od.rel_acceleration_ptp_rad_s2 == pytest.approx(2 * 2 * X_B * w**2 / R_B[1], rel=1e-3)
    assert od.rattle_index_w == 0.0  # F = 0 (free teeth model)
    # F v = 1e8 (3e-5 + 1e-5 s)(1e-5 w c): mean = (1e8 1e-5 w)^2 (9e-10/2 + 1e-10/8).
    ri = 1e8 * 1e-5 * w * math.sqrt(9e-10 / 2 + 1e-10 / 8)
    assert hs.rattle_index_w == pytest.approx(ri, rel=1e-6)
    assert table.overall_rattle_index == pytest.approx(math.sqrt(ri), rel=1e-6)
    assert hs.power_loss_w == pytest.approx(2.0)
    assert math.isnan(od.power_loss_w) is False and od.power_loss_w == 0.0
    # Total loss: mean over steps of 2 + (0.5 + 0.01 k) + 0 = 2.5 + 0.01 * 49.5.
    assert table.total_power_loss_w == pytest.approx(2.5 + 0.495)


def test_table_text_and_json(run_bag: Path) -> None:
    table = indices_from_bag(run_bag, skip_s=0.0)
    text = table.to_text()
    lines = text.splitlines()
    header = next(line for line in lines if line.startswith("mesh"))
    for unit in ("[N]", "[um]", "[m/s^2]", "[rad/s^2]", "[W]"):
        assert unit in header
    assert any(line.startswith("overdrive") and "double-sided" in line for line in lines)
    row = next(line for line in lines if line.startswith("headset"))
    assert f"{X_B * 1e6:.2f}" in row.split()  # x_b in um
    data = json.loads(table.to_json())
    assert [m["name"] for m in data["meshes"]] == ["headset", "overdrive"]
    assert data["meshes"][1]["impact_condition"] == "double-sided"
    assert data["meshes"][0]["half_backlash_m"] == X_B
    assert "overall_rattle_index_sqrt_w" in data


def test_json_nan_is_null(tmp_path: Path) -> None:
    path = tmp_path / "run"
    with BagWriter(path) as bw:
        bw.add_topic("/driveline/state")
        msg = builders.driveline_state_msg(
            0, 1_000_000, 1e-3, ["a"], [0.0], [1.0], [], [], [], ["m"], [X_B], [0.0],
            1e-3, 1, [0.0], [0.0], [0.0], [0.0],
        )
        bw.write_message("/driveline/state", 1_000_000, msg)
    data = json.loads(indices_from_bag(path).to_json())
    assert data["meshes"][0]["rel_acceleration_ptp_rad_s2"] is None  # r_b = 0
    assert data["meshes"][0]["power_loss_w"] is None  # no coupling named "m"


def test_bag_without_state_topic(tmp_path: Path) -> None:
    path = tmp_path / "run"
    with BagWriter(path) as bw:
        bw.add_topic("/clock")
        bw.write_message("/clock", 0, builders.clock_msg(0))
    with pytest.raises(AnalysisError, match="/driveline/state"):
        read_mesh_series(path)
    with pytest.raises(AnalysisError, match="does not exist"):
        read_mesh_series(tmp_path / "missing")


def _one_step_bag(path: Path, custom: dict[str, str]) -> Path:
    with BagWriter(path) as bw:
        for key, value in custom.items():
            bw.set_custom_data(key, value)
        bw.add_topic("/driveline/state")
        for k in range(4):
            msg = builders.driveline_state_msg(
                k, (k + 1) * 1_000_000, (k + 1) * 1e-3, ["a"], [0.0], [1.0], [], [], [], ["m"], [X_B],
                [0.05], 1e-3, 1, [0.0], [0.0], [0.0], [0.0],
            )
            bw.write_message("/driveline/state", (k + 1) * 1_000_000, msg)
    return path


def test_skip_none_uses_custom_data(tmp_path: Path) -> None:
    path = _one_step_bag(tmp_path / "run", {"indices.skip_s": "0.0025"})
    s = read_mesh_series(path, skip_s=None)
    assert s.skip_s == 0.0025
    np.testing.assert_allclose(s.mesh("m").time_s, [3e-3])  # samples at the step starts 0..3 ms
    assert indices_from_bag(path).skip_s == 0.0025  # default None -> stored value
    assert indices_from_bag(path, skip_s=0.0).skip_s == 0.0


def test_skip_none_without_custom_data_is_zero(tmp_path: Path) -> None:
    path = _one_step_bag(tmp_path / "run", {})
    assert read_mesh_series(path, skip_s=None).mesh("m").time_s.size == 4


def test_bad_skip(tmp_path: Path) -> None:
    path = _one_step_bag(tmp_path / "run", {"indices.skip_s": "soon"})
    with pytest.raises(AnalysisError, match="indices.skip_s"):
        read_mesh_series(path, skip_s=None)
    with pytest.raises(AnalysisError, match="skip_s must be >= 0"):
        read_mesh_series(path, skip_s=-1.0)


def test_a_state_topic_of_another_type_is_refused_naming_topic_and_type(tmp_path: Path, capsys) -> None:
    """Issue 17, row 9: /driveline/state recorded as std_msgs/msg/String made `indices` die of an
    AttributeError; the reader refuses any topic of the contract with another type, exit 2."""
    from transmission_sim.bag.typestore import typestore
    from transmission_sim.cli import main

    path = tmp_path / "wrong_type"
    string = typestore().types["std_msgs/msg/String"]
    with BagWriter(path) as bw:
        bw.add_topic("/driveline/state", "std_msgs/msg/String")
        bw.write_message("/driveline/state", 0, string(data="not a state"))
    with pytest.raises(AnalysisError, match=r"topic '/driveline/state' has type 'std_msgs/msg/String', expected "
                                            r"'transmission_sim_msgs/msg/DrivelineState'"):
        read_mesh_series(path)
    assert main(["indices", str(path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "std_msgs/msg/String" in err[0]
