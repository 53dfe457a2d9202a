"""The nodes take typed ROS parameters for what a launch file sets (issue 12): ``duration_s`` and
``exchange_step_s`` (seconds), ``set`` (a list of ``PATH=VALUE`` overrides, as ``--set``); a bad
value stops the node with exit 2 and one line naming the parameter and why, and a change after
start-up is refused by the parameter callback with its reason."""

from __future__ import annotations

import os
import subprocess
import sys
import time

import pytest

pytestmark = pytest.mark.ros

import rclpy
from rcl_interfaces.msg import Parameter as ParameterMsg
from rcl_interfaces.msg import ParameterType, ParameterValue
from rcl_interfaces.srv import SetParameters

from .test_run import ROOT, SCENARIO


def _node(*params: str) -> subprocess.Popen[str]:
    cmd = [sys.executable, "-m", "transmission_sim.nodes.engine_excitation", "--ros-args",
           "-p", f"scenario:={SCENARIO}", *[a for p in params for a in ("-p", p)]]
    return subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, cwd=ROOT,
                            env=dict(os.environ))


def _line_with(proc: subprocess.Popen[str], text: str, timeout_s: float = 60.0) -> str:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        line = proc.stdout.readline()
        if text in line:
            return line
        if not line and proc.poll() is not None:
            break
    raise AssertionError(f"no line with {text!r}")


def test_typed_parameters_choose_the_run_and_later_changes_are_refused_with_the_reason():
    # 0.3 s at 2 ms = 150 steps; the set item halves the substep (1e-5 -> 5e-6 s)
    proc = _node("duration_s:=0.3", "exchange_step_s:=0.002", "set:=['run.substep_s=5e-6']")
    try:
        line = _line_with(proc, "scenario ")
        assert "150 steps of 0.002 s (substep 5e-06 s)" in line, line
        context = rclpy.Context()
        rclpy.init(context=context)
        try:
            client_node = rclpy.create_node("ts_param_client", context=context)
            client = client_node.create_client(SetParameters, "/engine_excitation/set_parameters")
            assert client.wait_for_service(timeout_sec=30.0)
            request = SetParameters.Request(parameters=[ParameterMsg(
                name="duration_s", value=ParameterValue(type=ParameterType.PARAMETER_DOUBLE, double_value=3.0))])
            future = client.call_async(request)
            executor = rclpy.executors.SingleThreadedExecutor(context=context)
            executor.add_node(client_node)
            executor.spin_until_future_complete(future, timeout_sec=30.0)
            (result,) = future.result().results
        finally:
            rclpy.shutdown(context=context)
        assert not result.successful
        assert "duration_s is read once at start-up" in result.reason
    finally:
        proc.kill()
        proc.wait()


@pytest.mark.parametrize("param, says", [
    ("duration_s:=-1.0", "duration_s: Invalid parameter value (-1.0) for parameter. Reason: duration_s must be >= 0 s"),
    ("duration_s:=fast", "duration_s: Invalid parameter value (fast) for parameter. Reason: duration_s must be a number"),
    ("set:=['run.substep_s']", "set: Invalid parameter value (['run.substep_s']) for parameter. Reason: set item "
                               "'run.substep_s': expected PATH=VALUE"),
    ("set:=['run.substep_s=fast']", "run.substep_s: expected a number, got 'fast'"),  # the scenario's own check
])
def test_a_bad_parameter_stops_the_node_with_exit_2_and_one_line(param, says):
    proc = _node(param)
    out, _ = proc.communicate(timeout=60)
    assert proc.returncode == 2, out
    errors = [line for line in out.splitlines() if "error" in line]
    assert len(errors) == 1 and says in errors[0], out
