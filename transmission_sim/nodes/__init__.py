"""Thin ROS 2 adapters around ``model/`` and ``bag/``: one process and console script per node.

Nodes: ``engine_excitation``, ``tcu_replay``, ``driveline_integrator`` (lockstep master),
``housing_estimator``, ``recorder``. Each takes the ROS parameters ``scenario`` (path of a scenario
YAML) and ``overrides`` (JSON object of dotted-path overrides), so that the set can be started by
``transmission-sim run``, by a launch file or by ``ros2 run transmission_sim <node>``.
"""

__all__: list[str] = []
