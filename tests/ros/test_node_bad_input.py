"""Regression (issue 20): a node started on its own with a bad parameter exits 2 with one line
naming the parameter, not 1 with a ``TypeError`` traceback (``ModelError`` was built with one
argument in ``nodes/runtime.load_node_scenario``)."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

pytestmark = [pytest.mark.ros]

ROOT = Path(__file__).resolve().parents[2]
SCENARIO = ROOT / "config" / "scenarios" / "mt_rattle_3rd_overdrive.yaml"


def _node(tmp_path, *params):
    exe = shutil.which("driveline_integrator")
    assert exe is not None, "driveline_integrator console script not on PATH (run through tools/ros_env.sh)"
    cmd = [sys.executable, exe, "--ros-args"]
    for p in params:
        cmd += ["-p", p]
    env = dict(os.environ, ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST")
    return subprocess.run(cmd, capture_output=True, text=True, timeout=120, env=env, cwd=tmp_path)


@pytest.mark.parametrize(
    ("params", "names"),
    [
        ((), "scenario"),
        ((f"scenario:={SCENARIO}", "overrides:=[1]"), "overrides"),  # not a string parameter
        ((f"scenario:={SCENARIO}", "overrides:='\"[1]\"'"), "overrides"),  # a string, JSON, not an object
        ((f"scenario:={SCENARIO}", "overrides:='not json'"), "overrides"),  # a string, not JSON
        ((f"scenario:={SCENARIO}", "overrides:={bad yaml"), "overrides"),  # rcl cannot parse the rule
        ((f"scenario:={ROOT / 'no_such_scenario.yaml'}",), "no_such_scenario.yaml"),
    ],
)
def test_bad_parameter_exits_2_naming_it(tmp_path, params, names):
    res = _node(tmp_path, *params)
    assert res.returncode == 2, res.stderr
    assert "Traceback" not in res.stderr
    line = [ln for ln in res.stderr.splitlines() if "error:" in ln]
    assert len(line) == 1 and names in line[0], res.stderr
