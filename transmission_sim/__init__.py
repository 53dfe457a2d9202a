"""transmission_sim: a ROS 2 driveline simulator for transmission NVH (gear rattle)."""

__version__ = "0.1.0"
