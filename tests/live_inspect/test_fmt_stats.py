"""Pure parts of the inspection tools: field paths, YAML-ish text, array summaries, rate statistics.

Messages are rosbags objects built with transmission_sim.bag.builders (no rclpy needed); the
formatter treats rclpy messages the same way (field names from get_fields_and_field_types).
"""

import struct

import numpy as np
import pytest

from transmission_sim.bag import builders, typestore
from transmission_sim.inspect import InspectError
from transmission_sim.inspect.fmt import format_value, parse_path, select
from transmission_sim.inspect.stats import RateMeter, cdr_stamp_ns


def _state():
    n = 20
    return builders.driveline_state_msg(
        step=7, stamp_ns=7_000_000, time_s=0.008, body_names=["a", "b"], angle_rad=[1.0, 2.0],
        speed_rad_s=[100.0, 50.5], coupling_names=["s"], coupling_torque_nm=[3.0], coupling_loss_power_w=[0.0],
        mesh_names=["m1", "m2", "m3"], mesh_half_backlash_m=[5e-5] * 3, mesh_output_base_radius_m=[0.04] * 3,
        sample_period_s=5e-5, samples_per_step=n, mesh_displacement_m=np.zeros(3 * n),
        mesh_velocity_m_s=np.zeros(3 * n), mesh_acceleration_m_s2=np.zeros(3 * n),
        mesh_force_n=np.arange(3 * n, dtype=float))


def _diag():
    return builders.diagnostic_array_msg(1_500_000_000, [
        builders.diagnostic_status("driveline_integrator", 0, "lockstep", "transmission_sim",
                                   {"steps": "1500", "real_time_factor": "0.93"})])


def test_parse_path():
    assert parse_path("status[0].values") == ["status", 0, "values"]
    assert parse_path("header.stamp.sec") == ["header", "stamp", "sec"]
    assert parse_path("mesh_force_n[-1]") == ["mesh_force_n", -1]
    for bad in ("", "a.", ".a", "a..b", "[0]", "a b", "a[x]"):
        with pytest.raises(InspectError):
            parse_path(bad)


def test_select():
    msg = _state()
    assert select(msg, "step") == 7
    assert select(msg, "header.stamp.nanosec") == 7_000_000
    assert select(msg, "speed_rad_s[1]") == 50.5
    assert select(msg, "mesh_force_n[-1]") == 59.0
    assert select(_diag(), "status[0].values[1].value") == "0.93"
    with pytest.raises(InspectError, match=r"/x: --field 'spead_rad_s': .* has no field 'spead_rad_s' \(fields: header, step"):
        select(msg, "spead_rad_s", "topic /x")
    with pytest.raises(InspectError, match="index 5 out of range"):
        select(msg, "speed_rad_s[5]")
    with pytest.raises(InspectError, match="not an array"):
        select(msg, "step[0]")


def test_format_message_summarizes_long_arrays():
    text = format_value(_state())
    lines = text.splitlines()
    assert lines[:5] == ["header:", "  stamp:", "    sec: 0", "    nanosec: 7000000", "  frame_id: ''"]
    assert "step: 7" in lines
    assert "speed_rad_s: [100.0, 50.5]" in lines
    assert "mesh_force_n: [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, ..., 58.0, 59.0]  # 60 values, min 0.0, max 59.0" in lines
    full = format_value(_state(), max_items=None)
    assert "mesh_force_n: [" + ", ".join(f"{float(i)!r}" for i in range(60)) + "]" in full.splitlines()


def test_format_nested_lists_and_scalars():
    text = format_value(_diag())
    assert "status:\n- level: 0\n  name: driveline_integrator\n  message: lockstep" in text
    assert "  values:\n  - key: steps\n    value: '1500'" in text
    assert format_value(select(_diag(), "status[0].values[0]")) == "key: steps\nvalue: '1500'"
    assert format_value(float("nan")) == ".nan"
    assert format_value(12) == "12"


def test_rate_meter_exact_grid():
    m = RateMeter(window=100)
    assert m.stats() is None
    for k in range(201):  # 1 kHz wall, 1 kHz sim -> real-time factor 1
        m.add(5_000_000_000 + k * 1_000_000, k * 1_000_000)
    s = m.stats()
    assert s.window == 100 and s.count == 201
    assert s.rate_hz == pytest.approx(1000.0) and s.std_s == pytest.approx(0.0, abs=1e-15)
    assert s.min_s == s.max_s == pytest.approx(1e-3)
    assert s.sim_rate_hz == pytest.approx(1000.0) and s.real_time_factor == pytest.approx(1.0)


def test_rate_meter_bursts():
    """Bursts of 8 messages 0.1 ms apart every 10 ms (the /clock lookahead): rate, min, max, std by hand."""
    m = RateMeter(window=10_000)
    t = 0
    for burst in range(10):
        for i in range(8):
            m.add(burst * 10_000_000 + i * 100_000, (burst * 8 + i) * 1_000_000)
    s = m.stats()
    deltas = [1e-4] * 7 + ([10e-3 - 7e-4] + [1e-4] * 7) * 9
    mean = sum(deltas) / len(deltas)
    assert s.rate_hz == pytest.approx(1 / mean)
    assert s.min_s == pytest.approx(1e-4) and s.max_s == pytest.approx(9.3e-3)
    assert s.std_s == pytest.approx(float(np.std(deltas)))
    assert s.real_time_factor == pytest.approx((79e-3) / (90.7e-3))  # sim span / wall span


def test_cdr_stamp_of_serialized_messages():
    store = typestore()
    clock = bytes(store.serialize_cdr(builders.clock_msg(3_000_000_123), "rosgraph_msgs/msg/Clock"))
    assert cdr_stamp_ns(clock) == 3_000_000_123
    state = bytes(store.serialize_cdr(_state(), "transmission_sim_msgs/msg/DrivelineState"))
    assert cdr_stamp_ns(state) == 7_000_000
    assert cdr_stamp_ns(b"\x00\x00" + bytes(10)) is None  # big endian: not read
    assert struct.unpack_from("<I", clock, 4)[0] == 3
