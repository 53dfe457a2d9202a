"""Round trip: every topic written via write_message and via raw write() reads back equal."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from mcap.reader import make_reader

from transmission_sim.bag import TOPICS, BagReader, BagWriter

N_STEPS = 3  # as in conftest.bag_path
STEP_NS = 1_000_000


def assert_msg_equal(got: Any, want: Any, where: str) -> None:
    """Compare two rosbags messages field by field (NaN == NaN)."""
    assert got.__msgtype__ == want.__msgtype__, where
    for name in want.__dataclass_fields__:
        if name == "__msgtype__":
            continue
        g, w = getattr(got, name), getattr(want, name)
        here = f"{where}.{name}"
        if hasattr(w, "__msgtype__"):
            assert_msg_equal(g, w, here)
        elif isinstance(w, np.ndarray):
            assert isinstance(g, np.ndarray), here
            assert g.dtype == w.dtype, here
            np.testing.assert_array_equal(g, w, err_msg=here)
        elif isinstance(w, list) and w and hasattr(w[0], "__msgtype__"):
            assert len(g) == len(w), here
            for i, (gi, wi) in enumerate(zip(g, w, strict=True)):
                assert_msg_equal(gi, wi, f"{here}[{i}]")
        elif isinstance(w, float) and math.isnan(w):
            assert math.isnan(g), here
        else:
            assert g == w, here


def test_every_topic_reads_back_equal(bag_path: Path, samples: Any) -> None:
    seen: dict[str, int] = {t: 0 for t in TOPICS}
    with BagReader(bag_path) as r:
        for topic, time_ns, msg in r.messages():
            k = seen[topic]
            assert time_ns == k * STEP_NS
            assert_msg_equal(msg, samples(k)[topic], f"{topic}[{k}]")
            seen[topic] += 1
    assert seen == {t: N_STEPS for t in TOPICS}


def test_known_values_survive(bag_path: Path) -> None:
    with BagReader(bag_path) as r:
        msgs = [m for _, _, m in r.messages(["/driveline/state"])]
    m = msgs[1]
    assert m.step == 1 and m.header.stamp.sec == 0 and m.header.stamp.nanosec == 1_000_000
    assert m.time_s == 2e-3
    assert m.body_names == ["flywheel", "hub", "output"]
    np.testing.assert_array_equal(m.mesh_displacement_m, [1e-5, 2e-5])
    assert m.samples_per_step == 2


def test_topics_and_counts(bag_path: Path) -> None:
    with BagReader(bag_path) as r:
        topics = r.topics()
        assert topics == {t: (ty, N_STEPS) for t, ty in TOPICS.items()}
        assert r.count("/clock") == N_STEPS
        assert r.custom_data == {"scenario": "unit_test"}
        assert r.start_time_ns == 0


def test_metadata_yaml_version_9_and_counts(bag_path: Path) -> None:
    meta = yaml.safe_load((bag_path / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert meta["version"] == 9
    assert meta["storage_identifier"] == "mcap"
    assert meta["message_count"] == N_STEPS * len(TOPICS)
    assert meta["duration"]["nanoseconds"] == (N_STEPS - 1) * STEP_NS
    assert meta["starting_time"]["nanoseconds_since_epoch"] == 0
    assert len(meta["relative_file_paths"]) == 1
    assert (bag_path / meta["relative_file_paths"][0]).is_file()
    assert meta["custom_data"] == {"scenario": "unit_test"}
    counts = {e["topic_metadata"]["name"]: e["message_count"]
              for e in meta["topics_with_message_count"]}
    assert counts == {t: N_STEPS for t in TOPICS}
    for entry in meta["topics_with_message_count"]:
        tm = entry["topic_metadata"]
        assert tm["type"] == TOPICS[tm["name"]]
        assert tm["serialization_format"] == "cdr"
        assert tm["type_description_hash"].startswith("RIHS01_")
        assert tm["offered_qos_profiles"][0]["reliability"] == "reliable"


def test_mcap_chunks_are_zstd(bag_path: Path) -> None:
    mcaps = list(bag_path.glob("*.mcap"))
    assert len(mcaps) == 1
    with mcaps[0].open("rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        assert summary is not None
        assert summary.chunk_indexes
        assert {c.compression for c in summary.chunk_indexes} == {"zstd"}
        assert {s.encoding for s in summary.schemas.values()} == {"ros2msg"}
        assert {c.message_encoding for c in summary.channels.values()} == {"cdr"}
        assert summary.statistics is not None
        assert summary.statistics.message_count == N_STEPS * len(TOPICS)
        assert reader.get_header().profile == "ros2"


def test_large_bag_uses_several_chunks(tmp_path: Path, samples: Any) -> None:
    path = tmp_path / "big"
    payload = samples(0)["/housing/acceleration"]
    payload.acceleration_m_s2 = np.random.default_rng(0).normal(size=20_000)
    payload.samples_per_step = 10_000
    with BagWriter(path) as w:
        w.add_topic("/housing/acceleration")
        for k in range(20):
            w.write_message("/housing/acceleration", k * STEP_NS, payload)
    with next(path.glob("*.mcap")).open("rb") as f:
        summary = make_reader(f).get_summary()
    assert summary is not None
    assert len(summary.chunk_indexes) > 1
    assert {c.compression for c in summary.chunk_indexes} == {"zstd"}
    with BagReader(path) as r:
        assert r.count("/housing/acceleration") == 20
        for _, _, msg in r.messages():
            np.testing.assert_array_equal(msg.acceleration_m_s2, payload.acceleration_m_s2)
