"""QoS profiles of the simulator topics, passed into the nodes rather than chosen deep inside.

Lockstep traffic is reliable with a deep history so that no step is lost while a slower reader
(the recorder) catches up; ``/diagnostics`` is best kept shallow.
"""

from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy

from transmission_sim.bag.typestore import STEP_DEPTH, TOPIC_DEPTH  # the bags record these depths

STEP_QOS = QoSProfile(
    history=HistoryPolicy.KEEP_LAST,
    depth=STEP_DEPTH,
    reliability=ReliabilityPolicy.RELIABLE,
)

DIAGNOSTICS_QOS = QoSProfile(
    history=HistoryPolicy.KEEP_LAST,
    depth=TOPIC_DEPTH["/diagnostics"],
    reliability=ReliabilityPolicy.RELIABLE,
)
