"""Start the transmission_sim node set on a full ROS 2 Jazzy install (ros2 launch).

    ros2 launch transmission_sim transmission_sim.launch.py \
        scenario:=$(ros2 pkg prefix transmission_sim)/share/transmission_sim/config/scenarios/dct_upshift_1_to_4.yaml \
        out:=/tmp/run1 [mode:=lockstep|realtime] [record:=true] [duration:=S] [exchange_step:=S] \
        [set:="PATH=VALUE PATH=VALUE ..."]

The same nodes, parameters and start order as ``transmission-sim run``: both take them from
``transmission_sim.launcher.node_parameters`` (recorder, housing_estimator only with an FRF set,
engine_excitation, tcu_replay / tcu_controller / none for an external TCU, driveline_integrator).
``duration``, ``exchange_step`` and ``set`` (space-separated ``PATH=VALUE`` overrides, values read
as YAML, as ``--set``) go to every node as its typed ``duration_s``, ``exchange_step_s`` and
``set`` parameters, and size the run here. Discovery range and domain are the caller's
(ROS_AUTOMATIC_DISCOVERY_RANGE / ROS_DOMAIN_ID); ``transmission-sim run`` sets LOCALHOST and a
per-run domain, a launch file leaves that to the ROS setup it runs in. The scenario is read
with transmission_sim.model (no ROS) to size the run; bad input fails here with its message.
"""

from __future__ import annotations

from pathlib import Path

from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, OpaqueFunction
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node


def _nodes(context, *_args, **_kwargs):
    from transmission_sim.launcher import node_parameters
    from transmission_sim.model import load_scenario
    from transmission_sim.model.overrides import run_overrides

    def arg(name: str) -> str:
        return LaunchConfiguration(name).perform(context).strip()

    scenario_path = Path(arg("scenario")).absolute()
    out = Path(arg("out")).absolute()
    logs = out.with_name(out.name + ".logs")
    items = arg("set").split()
    typed = {"duration_s": float(arg("duration") or 0.0), "exchange_step_s": float(arg("exchange_step") or 0.0),
             "set": items}  # fmt: skip
    overrides = run_overrides({}, items, typed["duration_s"], typed["exchange_step_s"], source="launch argument set")
    scenario = load_scenario(scenario_path, overrides=overrides)  # bad input fails here, named
    logs.mkdir(parents=True, exist_ok=True)
    params = node_parameters(scenario_path, scenario, overrides, out, logs, realtime=arg("mode") == "realtime")
    for p in params.values():  # the nodes get the overrides as their typed parameters instead of JSON
        p["overrides"] = "{}"
    if arg("record").lower() not in ("1", "true", "yes"):
        params.pop("recorder")
        params["driveline_integrator"]["recorder"] = False
    if not items:
        typed.pop("set")  # an empty list has no ROS type
    return [Node(package="transmission_sim", executable=name, name=name, parameters=[p | typed])
            for name, p in params.items()]


def generate_launch_description() -> LaunchDescription:
    return LaunchDescription([
        DeclareLaunchArgument("scenario", description="scenario YAML (config/scenarios/...)"),
        DeclareLaunchArgument("out", default_value="/tmp/transmission_sim_run", description="bag directory (new)"),
        DeclareLaunchArgument("mode", default_value="lockstep", description="lockstep | realtime"),
        DeclareLaunchArgument("record", default_value="true", description="start the recorder"),
        DeclareLaunchArgument("duration", default_value="", description="run.duration_s (s); empty: the scenario's"),
        DeclareLaunchArgument("exchange_step", default_value="",
                              description="run.exchange_step_s (s); empty: the scenario's"),
        DeclareLaunchArgument("set", default_value="", description="overrides, space-separated PATH=VALUE"),
        OpaqueFunction(function=_nodes),
    ])
