"""launch/transmission_sim.launch.py starts what ``transmission-sim run`` starts (issue 12): the same
node set with the same parameters (both from ``launcher.node_parameters``), plus the typed
``duration_s`` / ``exchange_step_s`` / ``set`` parameters from its launch arguments.

launch and launch_ros have no wheels on PyPI, so this runs the launch file's own code against
minimal stand-ins of the four launch classes it uses (recording what it builds); ``ros2 launch``
itself is not exercised here.
"""

from __future__ import annotations

import importlib.util
import json
import sys
import types
from pathlib import Path

from transmission_sim.launcher import node_parameters
from transmission_sim.model import load_scenario

ROOT = Path(__file__).resolve().parents[2]
SCENARIO = ROOT / "config" / "scenarios" / "dct_upshift_1_to_4.yaml"


def _load_launch_file(monkeypatch):
    class Config:
        def __init__(self, name):
            self.name = name

        def perform(self, context):
            return context[self.name]

    def record(*args, **kwargs):
        return {"args": args, **kwargs}

    fakes = {
        "launch": types.SimpleNamespace(LaunchDescription=list),
        "launch.actions": types.SimpleNamespace(DeclareLaunchArgument=record, OpaqueFunction=record),
        "launch.substitutions": types.SimpleNamespace(LaunchConfiguration=Config),
        "launch_ros": types.SimpleNamespace(),
        "launch_ros.actions": types.SimpleNamespace(Node=record),
    }
    for name, module in fakes.items():
        monkeypatch.setitem(sys.modules, name, module)
    spec = importlib.util.spec_from_file_location("ts_launch", ROOT / "launch" / "transmission_sim.launch.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_launch_file_starts_the_run_node_set_with_its_parameters(tmp_path, monkeypatch):
    module = _load_launch_file(monkeypatch)
    description = module.generate_launch_description()
    defaults = {d["args"][0]: d.get("default_value", "") for d in description if d.get("args")}
    assert {"scenario", "out", "mode", "record", "duration", "exchange_step", "set"} <= set(defaults)
    out = tmp_path / "run"
    context = {**defaults, "scenario": str(SCENARIO), "out": str(out), "duration": "0.5",
               "set": "run.substep_s=5e-6 indices.skip_s=0.1"}
    opaque = next(d for d in description if "function" in d)
    nodes = opaque["function"](context)
    overrides = {"run.substep_s": "5e-6", "indices.skip_s": 0.1, "run.duration_s": 0.5}
    expected = node_parameters(SCENARIO, load_scenario(SCENARIO, overrides=overrides), overrides, out,
                               out.with_name("run.logs"))
    assert [n["executable"] for n in nodes] == list(expected)  # the same nodes, in the same order
    for node in nodes:
        (params,) = node["parameters"]
        want = expected[node["executable"]] | {"overrides": "{}", "duration_s": 0.5, "exchange_step_s": 0.0,
                                              "set": ["run.substep_s=5e-6", "indices.skip_s=0.1"]}
        assert params == want, node["executable"]
    recorder = next(n for n in nodes if n["executable"] == "recorder")["parameters"][0]
    assert json.loads(json.loads(recorder["custom_data"])["transmission_sim.overrides"]) == overrides
