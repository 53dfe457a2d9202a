"""Foxglove opens every bag: its own decoders read every channel of a bag of each shipped scenario.

The decoders are Foxglove's npm packages (``@mcap/core`` reads the MCAP and checks its CRCs,
``@foxglove/rosmsg`` parses the embedded ros2msg schemas, ``@foxglove/rosmsg2-serialization``
decodes the CDR), pinned with their integrity hashes in ``tools/foxglove_decode/package-lock.json``
and installed by ``npm ci``. Every value they decode is compared, bit for bit, with what
``mcap_ros2`` decodes from the same file: two independent readers, neither of them ours (issue 12).
"""

from __future__ import annotations

import json
import subprocess
from pathlib import Path
from typing import Any

import pytest
from foxglove_decoders import assert_same, foxglove_decode, from_foxglove, plain
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory

from transmission_sim.model import load_scenario
from transmission_sim.simulate import simulate

ROOT = Path(__file__).resolve().parents[2]
SCENARIOS = sorted((ROOT / "config" / "scenarios").glob("*.yaml"))
DURATION_S = 0.03


def mcap_ros2_messages(mcap_file: Path) -> tuple[list[tuple[str, int, Any]], set[str]]:
    with mcap_file.open("rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        channels = {c.topic for c in reader.get_summary().channels.values()}
        return [(c.topic, m.log_time, plain(msg)) for _, c, m, msg in reader.iter_decoded_messages()], channels


@pytest.mark.parametrize("path", SCENARIOS, ids=lambda p: p.stem)
def test_foxglove_decodes_every_channel_as_mcap_ros2_does(path, tmp_path, foxglove_decoder):
    overrides = {"run.duration_s": DURATION_S}
    simulate(load_scenario(path, overrides=overrides), tmp_path / "bag", overrides=overrides)
    (mcap_file,) = (tmp_path / "bag").glob("*.mcap")
    ref, channels = mcap_ros2_messages(mcap_file)
    fox = foxglove_decode(foxglove_decoder, "bag", mcap_file)
    assert len(fox) == len(ref) > 0
    for k, (f, (topic, log_time, value)) in enumerate(zip(fox, ref)):
        assert (f["topic"], int(f["log_time_ns"])) == (topic, log_time), f"message {k}"
        assert_same(from_foxglove(f["value"]), value, f"{path.stem} {topic} message {k}")
    decoded = {f["topic"] for f in fox}
    assert decoded == channels, f"channels without a message: {channels - decoded}"


def test_a_schema_naming_its_dependencies_pkg_msg_type_is_refused_by_foxglove(tmp_path, foxglove_decoder):
    """The form the bags had before issue 12 (``MSG: std_msgs/msg/Header``) is refused by
    Foxglove at the schema: guards that the decoder test above can fail."""
    from transmission_sim.bag import message_definition

    msgtype = "transmission_sim_msgs/msg/DrivelineState"
    schema = message_definition(msgtype)
    assert "MSG: std_msgs/Header\n" in schema
    old_form = schema.replace("MSG: std_msgs/Header", "MSG: std_msgs/msg/Header")
    frames = {"channels": {"/driveline/state": {"schemaName": msgtype, "schema": old_form}}, "frames": []}
    (tmp_path / "frames.json").write_text(json.dumps(frames))
    done = subprocess.run(["node", str(foxglove_decoder), "frames", str(tmp_path / "frames.json")],
                          capture_output=True, text=True, timeout=120)  # fmt: skip
    assert done.returncode == 1
    assert "/driveline/state" in done.stderr
    assert "Expected 1 top level type definition for 'std_msgs/Header'" in done.stderr
