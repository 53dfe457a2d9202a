"""The ROS node set in lockstep: same numbers as the offline run, complete bags, named failures.

Each test starts the five nodes as separate processes on loopback DDS (the test session's own
ROS_DOMAIN_ID, set in tests/conftest.py).
"""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from transmission_sim.bag import BagReader
from transmission_sim.launcher import RunError, stepping_started, run_nodes
from transmission_sim.model import load_scenario
from transmission_sim.simulate import simulate

pytestmark = [pytest.mark.ros, pytest.mark.slow]

ROOT = Path(__file__).resolve().parents[2]
SCENARIO = ROOT / "config" / "scenarios" / "mt_rattle_3rd_overdrive.yaml"
STEP_TOPICS = ("/clock", "/engine/excitation", "/tcu/command", "/driveline/state", "/housing/acceleration")
STATE_FIELDS = ("step", "time_s", "body_names", "angle_rad", "speed_rad_s", "coupling_names",
                "coupling_torque_nm", "coupling_loss_power_w", "mesh_names", "mesh_half_backlash_m",
                "mesh_output_base_radius_m", "sample_period_s", "samples_per_step", "mesh_displacement_m",
                "mesh_velocity_m_s", "mesh_acceleration_m_s2", "mesh_force_n")


def _decoded(bag, topic):
    with BagReader(bag) as reader:
        return [(t, msg) for _, t, msg in reader.messages([topic])]


def _equal(a, b):
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        return np.array_equal(np.asarray(a), np.asarray(b))
    if isinstance(a, (list, tuple)):
        return list(a) == list(b)
    return a == b


# seed 004's reduced model, the default (seed 004 in the vehicle: the firing_torque element, whose
# excitation the kernel evaluates, not the engine node) and a shifting driveline (seed 000 DCT:
# clutches locked and slipping, 2nd gear preselected with cone synchronization and dog engagement
# inside 0.2 s)
RUN_SCENARIOS = [SCENARIO, ROOT / "config" / "scenarios" / "mt_rattle_3rd_vehicle_950rpm.yaml",
                 ROOT / "config" / "scenarios" / "dct_upshift_1_to_4.yaml"]


@pytest.fixture(scope="module", params=RUN_SCENARIOS, ids=lambda p: p.stem)
def runs(tmp_path_factory, request):
    """One ROS lockstep run and one offline run of 0.2 s of each scenario."""
    overrides = {"run.duration_s": 0.2}
    scenario = load_scenario(request.param, overrides=overrides)
    tmp = tmp_path_factory.mktemp("runs")
    summary = run_nodes(request.param, scenario, overrides, tmp / "ros")
    simulate(scenario, tmp / "offline")
    return summary, tmp / "ros", tmp / "offline", int(round(0.2 / scenario.run.exchange_step_s))


def test_every_step_recorded_once(runs):
    summary, ros, _, n = runs
    assert summary.steps == n
    for topic in STEP_TOPICS:
        assert summary.message_counts[topic] == n, topic
    states = _decoded(ros, "/driveline/state")
    assert [m.step for _, m in states] == list(range(n))
    step_ns = states[1][0] - states[0][0]
    assert all(t == (m.step + 1) * step_ns for t, m in states)  # log time = stamp = sim time at the step's end
    assert all(t == round(m.time_s * 1e9) for t, m in states)  # the time the values refer to


def test_lockstep_run_equals_offline_run(runs):
    _, ros, offline, n = runs
    a, b = _decoded(ros, "/driveline/state"), _decoded(offline, "/driveline/state")
    assert len(a) == len(b) == n
    for (ta, ma), (tb, mb) in zip(a, b):
        assert ta == tb
        for field in STATE_FIELDS:
            assert _equal(getattr(ma, field), getattr(mb, field)), (ma.step, field)
    with BagReader(ros) as r, BagReader(offline) as o:
        ros_topics, offline_topics = set(r.topics()), set(o.topics())
    assert ros_topics == offline_topics | {"/diagnostics"}
    ha, hb = _decoded(ros, "/housing/acceleration"), _decoded(offline, "/housing/acceleration")
    assert all(np.array_equal(x.acceleration_m_s2, y.acceleration_m_s2) for (_, x), (_, y) in zip(ha, hb))
    assert len(ha) == len(hb) == n
    if "/driveline/bearing_forces" in ros_topics:  # a model with geometry (the DCT); else no such topic
        ba, bb = _decoded(ros, "/driveline/bearing_forces"), _decoded(offline, "/driveline/bearing_forces")
        assert len(ba) == len(bb) == n
        assert all(np.array_equal(x.force_n, y.force_n) and x.step == y.step for (_, x), (_, y) in zip(ba, bb))


def test_dead_node_is_named_and_bag_is_finalized(tmp_path):
    overrides = {"run.duration_s": 600.0}
    scenario = load_scenario(SCENARIO, overrides=overrides)
    t0 = time.monotonic()
    with pytest.raises(RunError, match="engine_excitation"):
        run_nodes(SCENARIO, scenario, overrides, tmp_path / "bag", kill_after_s={"engine_excitation": 2.0})
    assert time.monotonic() - t0 < 120.0 + 2.0 + scenario.run.lockstep_timeout_s  # start-up <= 120 s
    assert (tmp_path / "bag" / "metadata.yaml").exists()
    with BagReader(tmp_path / "bag") as reader:
        assert reader.count("/driveline/state") > 0


def test_sigint_to_run_finalizes_the_bag(tmp_path):
    env = dict(os.environ)
    proc = subprocess.Popen([sys.executable, "-m", "transmission_sim.cli", "run", str(SCENARIO),
                             "--out", str(tmp_path / "bag"), "--duration", "600"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env)
    log = tmp_path / "bag.logs" / "driveline_integrator.log"
    deadline = time.monotonic() + 120  # a cold numba cache makes the first start-up slow
    while time.monotonic() < deadline and not stepping_started(log):
        time.sleep(0.2)
    assert stepping_started(log), "the run did not start stepping"
    time.sleep(2.0)  # let it record some steps
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err.decode()
    with BagReader(tmp_path / "bag") as reader:
        assert reader.count("/driveline/state") > 0
