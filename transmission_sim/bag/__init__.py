"""Bag layer: rosbag2 (MCAP) read/write of the simulator topics, built on rosbags; no rclpy.

- :mod:`.typestore`: the typestore (ROS 2 Jazzy + ``msg_defs``), :data:`TOPICS`, schema texts.
- :mod:`.writer`: :class:`BagWriter` (metadata.yaml v9 + one zstd-chunked ``.mcap``).
- :mod:`.reader`: :class:`BagReader`.
- :mod:`.builders`: pure builders of rosbags message objects from plain values.
- :mod:`.encoders`: fixed-layout CDR encoders (and readers) of the high-rate messages, from arrays.
- :mod:`.cdr`: the stamp and the step read straight from serialized messages.
- :mod:`.errors`: :class:`BagError`, the only error raised here.
"""

from transmission_sim.bag import builders, cdr, encoders
from transmission_sim.bag.errors import BagError
from transmission_sim.bag.reader import BagReader
from transmission_sim.bag.typestore import (
    MSG_NAMES,
    MSG_PACKAGE,
    TOPICS,
    find_msg_dir,
    message_definition,
    type_hash,
    typestore,
)
from transmission_sim.bag.writer import DEFAULT_QOS, METADATA_VERSION, BagWriter

__all__ = [
    "DEFAULT_QOS",
    "METADATA_VERSION",
    "MSG_NAMES",
    "MSG_PACKAGE",
    "TOPICS",
    "BagError",
    "BagReader",
    "BagWriter",
    "builders",
    "cdr",
    "encoders",
    "find_msg_dir",
    "message_definition",
    "type_hash",
    "typestore",
]
