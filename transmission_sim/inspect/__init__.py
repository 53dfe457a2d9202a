"""Live inspection of a running simulation without ros2cli: topics, echo, hz, diag, Foxglove.

- :mod:`.commands`: the ``transmission-sim topics | echo | hz | diag`` commands (rclpy, imported
  lazily: importing this package needs no ROS).
- :mod:`.graph`: joining the ROS graph as an inspector (domain, discovery, types, QoS).
- :mod:`.fmt`: decoded messages -> YAML-ish text, field paths, array summaries (pure).
- :mod:`.stats`: inter-arrival statistics for ``hz`` and ``topics`` (pure).
- :mod:`.foxglove_bridge`: raw topics -> a foxglove-sdk WebSocket server on 127.0.0.1.
- :mod:`.errors`: :class:`InspectError` (bad topic / field / type: exit 2) and
  :class:`NoMessageError` (nothing arrived in time: exit 1).
"""

from transmission_sim.inspect.errors import InspectError, NoMessageError

__all__ = ["InspectError", "NoMessageError"]
