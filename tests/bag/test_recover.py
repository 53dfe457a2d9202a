"""``transmission-sim bag recover`` (issue 17, row 2): the ``.mcap`` of a writer that died, cut
anywhere, becomes a finished bag that rosbags and the ``mcap`` library read, holding exactly the
original's complete messages (bit for bit, in order), marked recovered."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from mcap.reader import make_reader

from transmission_sim.bag import BagReader, BagWriter
from transmission_sim.bag.errors import BagError
from transmission_sim.bag.recover import recover
from transmission_sim.bag.run_end import RUN_END_KEY, incomplete_note

from .conftest import sample_messages

ROOT = Path(__file__).resolve().parents[2]
N_STEPS = 3000  # several 1 MiB chunks of the sample messages


@pytest.fixture(scope="module")
def finished(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("orig") / "run"
    with BagWriter(path) as w:
        msgs = sample_messages(0)
        for topic in msgs:
            w.add_topic(topic)
        for k in range(N_STEPS):
            for topic, msg in sample_messages(k).items():
                w.write_message(topic, k * 1_000_000, msg)
    return path


def _raw(bag: Path) -> list[tuple[str, int, bytes]]:
    with BagReader(bag) as r:
        return [(t, ns, bytes(raw)) for t, ns, _, raw in r.raw_messages()]


def _crashed_copy(finished: Path, tmp: Path, fraction: float) -> Path:
    """The bag as a writer killed at ``fraction`` of the file would have left it: no metadata.yaml,
    the .mcap cut."""
    src = finished / f"{finished.name}.mcap"
    bag = tmp / "run"
    bag.mkdir()
    data = src.read_bytes()
    (bag / "run.mcap").write_bytes(data[: int(len(data) * fraction)])
    return bag


@pytest.mark.parametrize("fraction", [0.35, 0.8])
def test_a_cut_file_becomes_a_finished_bag_of_its_complete_messages(finished, tmp_path, fraction):
    original = _raw(finished)
    bag = _crashed_copy(finished, tmp_path, fraction)
    with pytest.raises(BagError):  # refused as it is
        BagReader(bag).open()
    res = subprocess.run([sys.executable, "-m", "transmission_sim.cli", "bag", "recover", str(bag)],
                         capture_output=True, text=True, cwd=ROOT, timeout=300)
    assert res.returncode == 0, res.stderr
    got = _raw(bag)
    assert 0 < len(got) < len(original)
    assert got == original[: len(got)]  # a prefix, bit for bit
    assert f"{len(got)} messages kept" in res.stdout
    with open(bag / "run.mcap", "rb") as fh:  # the mcap library's indexed reader takes it too
        assert sum(1 for _ in make_reader(fh).iter_messages()) == len(got)
    with BagReader(bag) as r:
        custom = r.custom_data
    assert custom[RUN_END_KEY].startswith("recovered after the writer died")
    assert incomplete_note(custom).startswith("the run did not complete (recovered")
    assert (bag / "run.mcap.partial").stat().st_size > 0  # the original is kept


def test_a_finished_bag_is_left_alone(finished, tmp_path):
    copy = tmp_path / "run"
    shutil.copytree(finished, copy)
    with pytest.raises(BagError, match="finished, nothing to recover"):
        recover(copy)


def test_flipped_bytes_in_a_chunk_are_refused_naming_the_chunk(finished, tmp_path):
    """Row 9: chunk CRCs were written as 0, so 64 flipped bytes in the middle of the file went
    unnoticed; now the writer writes them, the readers check them, and ours names the chunk."""
    bag = tmp_path / "run"
    shutil.copytree(finished, bag)
    mcap_path = bag / "run.mcap"
    with open(mcap_path, "rb") as fh:
        chunks = make_reader(fh).get_summary().chunk_indexes
    assert len(chunks) >= 3 and all(c.compression == "zstd" for c in chunks)
    second = chunks[1]
    data = bytearray(mcap_path.read_bytes())
    at = second.chunk_start_offset + second.chunk_length // 2
    data[at : at + 64] = bytes(b ^ 0xFF for b in data[at : at + 64])
    mcap_path.write_bytes(bytes(data))
    with pytest.raises(BagError, match=rf"run\.mcap: chunk 2 of {len(chunks)} at byte {second.chunk_start_offset}"):
        _raw(bag)
    res = subprocess.run([sys.executable, "-m", "transmission_sim.cli", "indices", str(bag), "--skip", "0"],
                         capture_output=True, text=True, cwd=ROOT, timeout=300)
    assert res.returncode == 2 and "chunk 2 of" in res.stderr and len(res.stderr.strip().splitlines()) == 1


def test_every_chunk_written_carries_its_crc(finished):
    with open(finished / f"{finished.name}.mcap", "rb") as fh:  # the mcap library checks them
        n = sum(1 for _ in make_reader(fh, validate_crcs=True).iter_messages())
    assert n == N_STEPS * len(sample_messages(0))
