"""A run stops at the first implausible or non-finite state and names the cause (issue 17 row 6).

The up-front RK4 estimate (``Simulator._check_stability``) refuses the substeps it predicts to
diverge; these tests bypass it (``RK4_LIMIT`` raised) to show the runtime net that catches what
any estimate misses: the step that goes too fast raises, names the sim time, the substep, the body
and the coupling whose torque grew first, and leaves the simulator at the start of that step; the
offline bag ends at the last good step and says how the run failed.
"""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import transmission_sim.model.simulator as simulator_module
from transmission_sim.analysis.series import read_mesh_series
from transmission_sim.bag.reader import BagReader
from transmission_sim.bag.run_end import RUN_END_KEY, STEPS_RECORDED_KEY
from transmission_sim.model import EngineInput, ModelError, Simulator, compile_model
from transmission_sim.model.simulator import SPEED_FLOOR_RAD_S, speed_limit

from .helpers import model, no_engine, state

ROOT = Path(__file__).resolve().parents[2]
H = 1e-4  # substep (s)


def _sim(c_drag: float, k_shaft: float = 10.0) -> Simulator:
    m = model({"a": 0.01, "b": 0.02}, [
        {"type": "shaft", "name": "s", "body_a": "a", "body_b": "b", "stiffness_nm_rad": k_shaft},
        {"type": "drag", "name": "d", "body": "b", "coefficient_nms_rad": c_drag},
    ])  # fmt: skip
    return Simulator(compile_model(m), exchange_step_s=1e-3, substep_s=H, output_rate_hz=1e3, engine_body="a")


def test_the_floor_is_20000_rpm_and_the_bound_scales_with_the_fastest_start_speed():
    assert SPEED_FLOOR_RAD_S == pytest.approx(20000 * 2 * math.pi / 60)
    cm = _sim(1.0).cm
    assert speed_limit(cm, np.array([100.0, -50.0])) == pytest.approx(SPEED_FLOOR_RAD_S)
    assert speed_limit(cm, np.array([0.0, -300.0])) == pytest.approx(3000.0)  # 10 x |start speed|


def test_a_numerical_blow_up_stops_at_the_substep_predicted_by_rk4_and_names_the_drag(monkeypatch):
    # drag rate c/I_b = 800 / 0.02 = 4e4 1/s, z = -rate * h = -4: RK4's amplification
    # R(z) = 1 + z + z^2/2 + z^3/6 + z^4/24 = -1 + 8 - 10.667 + 10.667... = 5 per substep.
    # From 100 rad/s, body b reaches |100 R| = 500 after one substep and 2500 > 2094 rad/s after two.
    monkeypatch.setattr(simulator_module, "RK4_LIMIT", 1e9)
    z = -800.0 / 0.02 * H
    amplification = abs(1 + z + z**2 / 2 + z**3 / 6 + z**4 / 24)
    assert amplification == pytest.approx(5.0)
    first_over = next(i for i in range(1, 20) if 100.0 * amplification**i > SPEED_FLOOR_RAD_S)
    sim = _sim(800.0)
    sim.reset(state([0.0, 0.0], [100.0, 100.0]))
    before = sim.state
    with pytest.raises(ModelError) as err:
        sim.step(no_engine())
    text = str(err.value)
    assert f"substep {first_over} of 10" in text and f"t = {first_over * H:.9g} s" in text
    assert "body 'b'" in text and "the torque that grew first: coupling 'd'" in text
    assert sim.step_index == 0 and np.array_equal(sim.state, before)  # left at the start of the step


def test_a_stable_drag_does_not_trip_the_bound():
    sim = _sim(20.0)  # z = -0.1: R = 0.905, a decay
    sim.reset(state([0.0, 0.0], [100.0, 100.0]))
    outs = [sim.step(no_engine()) for _ in range(50)]
    assert outs[-1].speed_rad_s[1] < 100.0


def test_a_steady_excess_torque_stops_when_the_speed_passes_the_bound_and_says_no_torque_grew():
    # 300 N m on a stiffly coupled pair of 0.03 kg m^2 from rest: omega = 1e4 t rad/s, so the
    # 2094 rad/s bound is passed at t = 0.2094 s, in step 209 (1 ms steps)
    sim = _sim(0.0, k_shaft=1e4)
    sim.reset(state([0.0, 0.0], [0.0, 0.0]))
    engine = EngineInput(300.0, [1.0], [0.0], [0.0])
    crossing = SPEED_FLOOR_RAD_S / (300.0 / 0.03)
    with pytest.raises(ModelError) as err:
        for _ in range(400):
            sim.step(engine)
    assert abs(sim.step_index - int(crossing / 1e-3)) <= 1
    text = str(err.value)
    assert "no coupling torque grew 10 x" in text and "engine mean torque 300 N m on 'a'" in text


def test_simulate_keeps_the_steps_before_the_failure_and_says_it_failed(tmp_path):
    out = tmp_path / "bag"
    res = subprocess.run([sys.executable, "-m", "transmission_sim.cli", "simulate",
                          str(ROOT / "config/scenarios/mt_rattle_3rd_overdrive.yaml"), "--out", str(out),
                          "--duration", "0.2", "--set", "engine.mean_torque_nm=1e4"],
                         capture_output=True, text=True, cwd=ROOT, timeout=300)  # fmt: skip
    assert res.returncode == 2, res.stderr
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and "beyond the plausible 2094 rad/s" in lines[0], res.stderr
    step = int(lines[0].split("Simulator: step ")[1].split(":")[0])
    assert 0 < step < 200
    series = read_mesh_series(out)
    assert series.speed_rad_s.shape[0] == step  # every step before the failed one, none after
    assert np.all(np.isfinite(series.speed_rad_s)) and np.abs(series.speed_rad_s).max() <= SPEED_FLOOR_RAD_S
    with BagReader(out) as bag:
        custom = bag.custom_data
    assert custom[RUN_END_KEY].startswith(f"failed at step {step}") and custom[STEPS_RECORDED_KEY] == str(step)
