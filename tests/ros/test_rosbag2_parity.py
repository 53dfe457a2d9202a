"""The bags say what rosbag2 would say of the same run (issue 12): ``ros_distro``, each channel's
``topic_type_hash`` and the offered QoS the publishers really use.

The type hashes are taken from ROS itself: rclpy publishers of each message type (rosidl
typesupport, built from msg_defs) announce ``topic_type_hash`` in the graph, independent of the
rosbags typestore that writes the bags. The depths are those of the nodes' QoS profiles
(nodes/qos.py), with which every node creates its publishers.
"""

from __future__ import annotations

import time

import pytest
import yaml

pytestmark = pytest.mark.ros

import rclpy
from mcap.reader import make_reader

from transmission_sim.bag import TOPICS
from transmission_sim.inspect.graph import import_message
from transmission_sim.model import load_scenario
from transmission_sim.nodes.qos import DIAGNOSTICS_QOS, STEP_QOS
from transmission_sim.simulate import simulate
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SCENARIO = ROOT / "config" / "scenarios" / "dct_upshift_1_to_4.yaml"  # geometry and housing: every step topic


def _graph_type_hashes() -> dict[str, str]:
    """``topic_type_hash`` of each simulator topic as the ROS graph reports it for an rclpy publisher."""
    context = rclpy.Context()
    rclpy.init(context=context)
    try:
        node = rclpy.create_node("ts_parity_probe", context=context)
        for topic, msgtype in TOPICS.items():
            node.create_publisher(import_message(msgtype, topic), topic, 1)
        hashes: dict[str, str] = {}
        deadline = time.monotonic() + 10.0
        while len(hashes) < len(TOPICS) and time.monotonic() < deadline:
            for topic in TOPICS:
                infos = node.get_publishers_info_by_topic(topic)
                if infos:
                    hashes[topic] = str(infos[0].topic_type_hash)
            time.sleep(0.05)
        node.destroy_node()
        return hashes
    finally:
        rclpy.shutdown(context=context)


def test_bag_metadata_and_channels_say_what_rosbag2_would(tmp_path):
    overrides = {"run.duration_s": 0.005}
    simulate(load_scenario(SCENARIO, overrides=overrides), tmp_path / "bag", overrides=overrides)
    info = yaml.safe_load((tmp_path / "bag" / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert info["ros_distro"] == "jazzy"
    hashes = _graph_type_hashes()
    assert set(hashes) == set(TOPICS) and all(h.startswith("RIHS01_") for h in hashes.values())
    recorded = {t["topic_metadata"]["name"]: t["topic_metadata"] for t in info["topics_with_message_count"]}
    assert set(recorded) == set(TOPICS) - {"/diagnostics"}  # simulate has no diagnostics publisher
    for topic, meta in recorded.items():
        assert meta["type_description_hash"] == hashes[topic], topic
        (qos,) = meta["offered_qos_profiles"]
        expected = DIAGNOSTICS_QOS if topic == "/diagnostics" else STEP_QOS
        assert (qos["history"], qos["depth"], qos["reliability"], qos["durability"]) == (
            "keep_last", expected.depth, "reliable", "volatile"), topic
    assert STEP_QOS.depth == 10_000
    (mcap_file,) = (tmp_path / "bag").glob("*.mcap")
    with mcap_file.open("rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        channels = {c.topic: c for c in summary.channels.values()}
        rosbag2_record = next(m for m in reader.iter_metadata() if m.name == "rosbag2")
    assert set(channels) == set(recorded)
    for topic, channel in channels.items():
        assert channel.metadata["topic_type_hash"] == hashes[topic], topic
        assert yaml.safe_load(channel.metadata["offered_qos_profiles"])[0]["depth"] == STEP_QOS.depth
    assert "ros_distro: jazzy" in rosbag2_record.metadata.get("serialized_metadata", "")


def test_a_recorded_run_has_every_topic_with_the_depth_its_publisher_uses(tmp_path):
    """The recorder of a lockstep run writes the same QoS, /diagnostics with its own depth."""
    from transmission_sim.launcher import run_nodes

    overrides = {"run.duration_s": 0.02}
    scn = load_scenario(SCENARIO, overrides=overrides)
    run_nodes(SCENARIO, scn, overrides, tmp_path / "run")
    info = yaml.safe_load((tmp_path / "run" / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    depths = {t["topic_metadata"]["name"]: t["topic_metadata"]["offered_qos_profiles"][0]["depth"]
              for t in info["topics_with_message_count"]}
    assert depths == {**{t: STEP_QOS.depth for t in TOPICS}, "/diagnostics": DIAGNOSTICS_QOS.depth}
    assert info["ros_distro"] == "jazzy"
