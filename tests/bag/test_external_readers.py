"""Bags are readable by third-party readers using only what is embedded in the bag.

The bag is written by the ``bag_path`` fixture (which uses transmission_sim); the reading code in
this module imports NOTHING from transmission_sim: types come from the schemas in the .mcap.
The expected values are the literals the fixture writes (conftest.sample_messages).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import yaml
from mcap.reader import make_reader
from mcap.records import Chunk
from mcap.stream_reader import StreamReader
from mcap_ros2.decoder import DecoderFactory
from rosbags.highlevel import AnyReader
from rosbags.rosbag2 import Reader
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

N_STEPS = 3
EXPECTED_TOPICS = {
    "/clock": "rosgraph_msgs/msg/Clock",
    "/engine/excitation": "transmission_sim_msgs/msg/EngineExcitation",
    "/tcu/command": "transmission_sim_msgs/msg/TcuCommand",
    "/driveline/state": "transmission_sim_msgs/msg/DrivelineState",
    "/driveline/bearing_forces": "transmission_sim_msgs/msg/BearingForces",
    "/housing/acceleration": "transmission_sim_msgs/msg/HousingAcceleration",
    "/diagnostics": "diagnostic_msgs/msg/DiagnosticArray",
}


def check_values(topic: str, k: int, msg: Any) -> None:
    """Check the literals conftest.sample_messages(k) puts into each topic."""
    if topic == "/clock":
        assert (msg.clock.sec, msg.clock.nanosec) == (0, k * 1_000_000)
        return
    if topic == "/diagnostics":
        status = msg.status[0]
        assert (status.name, status.level, status.message) == ("driveline", 1, "late inputs")
        assert (status.values[0].key, status.values[0].value) == ("late", str(k))
        return
    assert msg.step == k
    assert msg.header.stamp.nanosec == k * 1_000_000
    if topic == "/engine/excitation":
        assert msg.mean_torque_nm == 120.0 + k
        assert list(msg.order) == [3.0, 6.0]
        assert list(msg.amplitude_nm) == [40.0, 10.0 + k]
    elif topic == "/tcu/command":
        assert math.isnan(msg.engine_torque_request_nm)
        assert msg.throttle == 0.2 and msg.brake_pressure_pa == 1.5e5
        assert list(msg.clutch_names) == ["c1"] and list(msg.clutch_capacity_nm) == [300.0 + k]
        assert list(msg.sleeve_names) == ["s1"] and list(msg.sleeve_position_m) == [0.004]
    elif topic == "/driveline/state":
        assert list(msg.body_names) == ["flywheel", "hub", "output"]
        assert list(msg.speed_rad_s) == [99.0, 98.5, 30.25]
        assert list(msg.coupling_torque_nm) == [150.0, -3.5]
        assert list(msg.mesh_names) == ["headset"]
        assert list(msg.mesh_half_backlash_m) == [5.0e-5]
        assert msg.samples_per_step == 2 and msg.sample_period_s == 5.0e-4
        assert list(msg.mesh_displacement_m) == [1e-5 * k, 2e-5]
        assert list(msg.mesh_force_n) == [500.0, 0.0]
    elif topic == "/driveline/bearing_forces":
        assert list(msg.bearing_names) == ["b1"]
        assert list(msg.force_n) == [float(i + k) for i in range(6)]
    elif topic == "/housing/acceleration":
        assert list(msg.channel_names) == ["p1_x", "p1_y"]
        assert list(msg.acceleration_m_s2) == [0.1, 0.2, 0.3, 0.4 + k]
        assert msg.frf_set == "synthetic_mt_housing"
    else:
        raise AssertionError(topic)


def test_anyreader_with_embedded_definitions_only(bag_path: Path) -> None:
    seen = {t: 0 for t in EXPECTED_TOPICS}
    with AnyReader([bag_path]) as reader:  # no default_typestore: embedded schemas only
        assert {c.topic: c.msgtype for c in reader.connections} == EXPECTED_TOPICS
        for conn, timestamp, raw in reader.messages():
            msg = reader.deserialize(raw, conn.msgtype)
            check_values(conn.topic, seen[conn.topic], msg)
            assert timestamp == seen[conn.topic] * 1_000_000
            seen[conn.topic] += 1
    assert seen == {t: N_STEPS for t in EXPECTED_TOPICS}


def test_rosbag2_reader_with_typestore_from_schemas(bag_path: Path) -> None:
    store = get_typestore(Stores.EMPTY)
    seen = {t: 0 for t in EXPECTED_TOPICS}
    with Reader(bag_path) as reader:
        for conn in reader.connections:
            store.register(get_types_from_msg(conn.msgdef.data, conn.msgtype))
        for conn in reader.connections:
            assert store.hash_rihs01(conn.msgtype) == conn.digest  # schema matches metadata hash
        for conn, _, raw in reader.messages():
            check_values(conn.topic, seen[conn.topic], store.deserialize_cdr(raw, conn.msgtype))
            seen[conn.topic] += 1
    assert seen == {t: N_STEPS for t in EXPECTED_TOPICS}


def test_mcap_ros2_decoder_with_embedded_schemas(bag_path: Path) -> None:
    meta = yaml.safe_load((bag_path / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    (name,) = meta["relative_file_paths"]
    seen = {t: 0 for t in EXPECTED_TOPICS}
    with (bag_path / name).open("rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        for schema, channel, message, msg in reader.iter_decoded_messages():
            assert schema is not None and schema.encoding == "ros2msg"
            assert schema.name == EXPECTED_TOPICS[channel.topic]
            assert channel.message_encoding == "cdr"
            check_values(channel.topic, seen[channel.topic], msg)
            assert message.log_time == seen[channel.topic] * 1_000_000
            seen[channel.topic] += 1
    assert seen == {t: N_STEPS for t in EXPECTED_TOPICS}


def test_mcap_stream_reader_without_summary(bag_path: Path) -> None:
    """A streaming (non-seeking) read, as a tool tailing the file or recovering it would do."""
    (mcap_file,) = bag_path.glob("*.mcap")
    with mcap_file.open("rb") as f:
        chunks = [r for r in StreamReader(f, emit_chunks=True).records if isinstance(r, Chunk)]
    assert chunks and all(c.compression == "zstd" for c in chunks)
