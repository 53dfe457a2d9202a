"""rclpy serialization and rosbags deserialization agree field by field, both ways.

The .msg files of msg_defs feed both rosidl (rclpy typesupport) and the rosbags typestore; this
checks the two views of the same bytes, for every message type, with values chosen by hand.
"""

import math

import numpy as np
import pytest

pytestmark = pytest.mark.ros

import rclpy.serialization as rclpy_serialization
import transmission_sim_msgs.msg as msgs
from builtin_interfaces.msg import Time
from std_msgs.msg import Header

from transmission_sim.bag import typestore

VALUES = {
    "EngineExcitation": dict(step=7, mean_torque_nm=81.5, order=[3.0, 6.0, 9.0],
                             amplitude_nm=[120.0, 40.0, -5.5], phase_rad=[0.0, 0.25, math.pi]),
    "TcuCommand": dict(step=2**40 + 3, engine_torque_request_nm=float("nan"), throttle=0.2,
                       brake_pressure_pa=1.5e5, clutch_names=["K1", "K2"], clutch_capacity_nm=[300.0, 2.0],
                       sleeve_names=["s13"], sleeve_position_m=[-0.0085]),
    "DrivelineState": dict(step=11, time_s=0.012, body_names=["flywheel", "hub"], angle_rad=[1.5, -2.25],
                           speed_rad_s=[99.5, 100.125], coupling_names=["clutch"], coupling_torque_nm=[80.0],
                           coupling_loss_power_w=[3.5], mesh_names=["headset", "od"],
                           mesh_half_backlash_m=[5e-5, 5e-5], mesh_output_base_radius_m=[0.04, 0.03],
                           sample_period_s=5e-5, samples_per_step=2,
                           mesh_displacement_m=[1e-6, -2e-6, 3e-6, -4e-6], mesh_velocity_m_s=[0.1, 0.2, 0.3, 0.4],
                           mesh_acceleration_m_s2=[10.0, -20.0, 30.0, -40.0], mesh_force_n=[100.0, 0.0, 250.0, 1.0]),
    "BearingForces": dict(step=1, sample_period_s=5e-5, samples_per_step=1, bearing_names=["b1"],
                          force_n=[1.0, -2.0, 3.0]),
    "HousingAcceleration": dict(step=4, sample_period_s=5e-5, samples_per_step=2, channel_names=["p1_x"],
                                acceleration_m_s2=[0.5, -0.5], frf_set="synthetic_mt_housing"),
}
STAMP = (12, 345_000_000)


def _same(a, b):
    if isinstance(b, (list, tuple, np.ndarray)) or hasattr(b, "__array__") or type(b).__name__ == "array":
        a_list, b_list = list(a), list(b)
        assert len(a_list) == len(b_list)
        for x, y in zip(a_list, b_list):
            _same(x, y)
    elif isinstance(b, float) and math.isnan(b):
        assert math.isnan(a)
    else:
        assert a == b


@pytest.mark.parametrize("name", sorted(VALUES))
def test_rclpy_to_rosbags(name):
    cls = getattr(msgs, name)
    msg = cls(header=Header(stamp=Time(sec=STAMP[0], nanosec=STAMP[1]), frame_id="f"), **VALUES[name])
    data = bytes(rclpy_serialization.serialize_message(msg))
    decoded = typestore().deserialize_cdr(data, f"transmission_sim_msgs/msg/{name}")
    assert (decoded.header.stamp.sec, decoded.header.stamp.nanosec) == STAMP
    assert decoded.header.frame_id == "f"
    for field, value in VALUES[name].items():
        _same(getattr(decoded, field), value)


@pytest.mark.parametrize("name", sorted(VALUES))
def test_rosbags_to_rclpy(name):
    store = typestore()
    msgtype = f"transmission_sim_msgs/msg/{name}"
    time_cls = store.types["builtin_interfaces/msg/Time"]
    header_cls = store.types["std_msgs/msg/Header"]
    fields = {k: (np.asarray(v, dtype=np.float64) if isinstance(v, list) and v and isinstance(v[0], float) else v)
              for k, v in VALUES[name].items()}
    msg = store.types[msgtype](header=header_cls(stamp=time_cls(sec=STAMP[0], nanosec=STAMP[1]), frame_id="f"),
                               **fields)
    data = bytes(store.serialize_cdr(msg, msgtype))
    decoded = rclpy_serialization.deserialize_message(data, getattr(msgs, name))
    assert (decoded.header.stamp.sec, decoded.header.stamp.nanosec) == STAMP
    for field, value in VALUES[name].items():
        _same(getattr(decoded, field), value)
