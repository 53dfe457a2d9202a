"""Start the transmission_sim node set on a full ROS 2 Jazzy install (ros2 launch).

    ros2 launch transmission_sim transmission_sim.launch.py \
        scenario:=$(ros2 pkg prefix transmission_sim)/share/transmission_sim/config/scenarios/dct_upshift_1_to_4.yaml \
        out:=/tmp/run1 [mode:=lockstep|realtime] [record:=true]

The same nodes, parameters and start order as ``transmission-sim run`` (launcher.py): recorder,
housing_estimator (only if the scenario names an FRF set), engine_excitation, tcu_replay (not for
``tcu: {kind: external}``; tcu_controller instead for ``kind: controller``), driveline_integrator. Discovery range and domain are the caller's
(ROS_AUTOMATIC_DISCOVERY_RANGE / ROS_DOMAIN_ID); ``transmission-sim run`` sets LOCALHOST and a
per-run domain, a launch file leaves that to the ROS setup it runs in. The scenario is read
with transmission_sim.model (no ROS) to size the run; bad input fails here with its message.
"""

from __future__ import annotations

import json

from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, OpaqueFunction
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node


def _nodes(context, *_args, **_kwargs):
    from transmission_sim.model import load_scenario
    from transmission_sim.nodes.pacing import DEFAULT_RT_PRIORITY, realtime_source_parameters
    from transmission_sim.simulate import run_metadata

    scenario_path = LaunchConfiguration("scenario").perform(context)
    out = LaunchConfiguration("out").perform(context)
    mode = LaunchConfiguration("mode").perform(context)
    record = LaunchConfiguration("record").perform(context).lower() in ("1", "true", "yes")
    scenario = load_scenario(scenario_path)
    n_steps = scenario.run.n_steps
    with_housing = scenario.housing.frf is not None
    common = {"scenario": scenario_path, "overrides": "{}"}
    actions = []
    if record:
        actions.append(Node(package="transmission_sim", executable="recorder", name="recorder", parameters=[{
            **common, "bag": out, "final_step": n_steps - 1,
            "complete_topics": "/driveline/state" + (",/housing/acceleration" if with_housing else ""),
            "custom_data": json.dumps(run_metadata(scenario, {})),
        }]))
    if with_housing:
        actions.append(Node(package="transmission_sim", executable="housing_estimator", name="housing_estimator",
                            parameters=[common]))
    # realtime: the sources publish ahead of /clock, step k takes its own inputs (nodes/clock_source.py)
    source = {**common, **(realtime_source_parameters() if mode == "realtime" else {})}
    actions.append(Node(package="transmission_sim", executable="engine_excitation", name="engine_excitation",
                        parameters=[source]))
    if scenario.tcu.kind == "controller":  # closed loop: answers /driveline/state k-1 with /tcu/command k
        actions.append(Node(package="transmission_sim", executable="tcu_controller", name="tcu_controller",
                            parameters=[common]))
    elif scenario.tcu.kind != "external":
        actions.append(Node(package="transmission_sim", executable="tcu_replay", name="tcu_replay",
                            parameters=[source]))
    actions.append(Node(package="transmission_sim", executable="driveline_integrator", name="driveline_integrator",
                        parameters=[{**common, "mode": mode, "housing": with_housing, "recorder": record,
                                     **({"rt_priority": DEFAULT_RT_PRIORITY} if mode == "realtime" else {})}]))
    return actions


def generate_launch_description() -> LaunchDescription:
    return LaunchDescription([
        DeclareLaunchArgument("scenario", description="scenario YAML (config/scenarios/...)"),
        DeclareLaunchArgument("out", default_value="/tmp/transmission_sim_run", description="bag directory (new)"),
        DeclareLaunchArgument("mode", default_value="lockstep", description="lockstep | realtime"),
        DeclareLaunchArgument("record", default_value="true", description="start the recorder"),
        OpaqueFunction(function=_nodes),
    ])
