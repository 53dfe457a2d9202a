"""Rebuild a finished bag from the ``.mcap`` of a writer that never finished (SIGKILL, a crash).

Such a directory has no ``metadata.yaml`` and its ``.mcap`` no summary section: rosbag2 and
rosbags refuse it, and ``mcap``'s indexed reader fails on the cut end. :func:`recover` reads the
file as a stream (``mcap.stream_reader``) up to the first record that is cut or unreadable,
writes every complete message into a new bag of the same name (:class:`BagWriter`: summary,
index, ``metadata.yaml``), marks it recovered in ``custom_data`` (``bag/run_end.py``) and keeps the
original file beside it as ``<name>.mcap.partial``. Messages of the chunk that was being written
when the writer died were never on disk and cannot be recovered.
"""

from __future__ import annotations

import shutil
import struct
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

from mcap.exceptions import McapError
from mcap.records import Channel, Message, Schema
from mcap.stream_reader import StreamReader

from transmission_sim.bag import cdr
from transmission_sim.bag.errors import BagError
from transmission_sim.bag.run_end import run_end_data
from transmission_sim.bag.writer import BagWriter

__all__ = ["Recovery", "recover"]

STATE_TOPIC = "/driveline/state"


@dataclass(frozen=True)
class Recovery:
    """What :func:`recover` kept."""

    bag_path: Path
    messages: int
    topics: dict[str, int] = field(default_factory=dict)
    stopped: str = ""            # why the scan ended: "end of file" or the cut record
    partial_file: Path | None = None

    def to_text(self) -> str:
        lines = [f"recovered        {self.bag_path} ({self.messages} messages kept; scan ended: {self.stopped})"]
        lines += [f"  {topic:<26} {count} messages" for topic, count in sorted(self.topics.items())]
        lines += [f"original file    {self.partial_file}"]
        return "\n".join(lines)


def recover(path: Path | str, custom_data: dict[str, str] | None = None, planned_steps: int = -1) -> Recovery:
    """Rebuild the unfinished bag directory ``path`` in place (module docstring).

    ``custom_data`` (e.g. the run's ``run_metadata``) is written into the new ``metadata.yaml``
    with the run end ``recovered after the writer died``; ``planned_steps`` is the run's step count
    if known (-1: unknown).

    Raises:
        BagError: ``path`` is not a directory, is already finished, or holds no ``.mcap`` or
            nothing readable.
    """
    path = Path(path)
    if not path.is_dir():
        raise BagError(f"{path}: not a bag directory")
    if (path / "metadata.yaml").exists():
        raise BagError(f"{path}: has a metadata.yaml: the bag is finished, nothing to recover")
    files = sorted(path.glob("*.mcap"))
    if len(files) != 1:
        raise BagError(f"{path}: expected one .mcap file to recover, found {len(files)}")
    source = files[0]
    with tempfile.TemporaryDirectory(prefix=".recover_", dir=path.parent) as tmp:
        new = Path(tmp) / path.name
        counts, stopped = _copy_complete_messages(source, new, custom_data or {}, planned_steps)
        built = new / f"{path.name}.mcap"
        partial = path / f"{source.name}.partial"
        source.rename(partial)
        shutil.move(str(built), str(path / built.name))
        shutil.move(str(new / "metadata.yaml"), str(path / "metadata.yaml"))  # last: the bag is valid from here
    return Recovery(bag_path=path, messages=sum(counts.values()), topics=counts, stopped=stopped, partial_file=partial)


def _copy_complete_messages(source: Path, new: Path, custom: dict[str, str],
                            planned: int) -> tuple[dict[str, int], str]:
    """Stream ``source`` into a new bag at ``new``; (messages per topic, why the scan ended)."""
    schemas: dict[int, Schema] = {}
    topics: dict[int, str] = {}
    counts: dict[str, int] = {}
    last_step = -1
    stopped = "end of file"
    with open(source, "rb") as fh, BagWriter(new) as writer:
        reader = StreamReader(fh, skip_magic=False, record_size_limit=1 << 30)
        try:
            for record in reader.records:
                if isinstance(record, Schema):
                    schemas[record.id] = record
                elif isinstance(record, Channel):
                    schema = schemas.get(record.schema_id)
                    if schema is None:
                        raise BagError(f"{source}: channel {record.topic!r} names schema {record.schema_id}, "
                                       "which the file does not define")
                    writer.add_topic(record.topic, schema.name)
                    topics[record.id] = record.topic
                    counts[record.topic] = 0
                elif isinstance(record, Message) and record.channel_id in topics:
                    topic = topics[record.channel_id]
                    writer.write(topic, record.log_time, record.data)
                    counts[topic] += 1
                    if topic == STATE_TOPIC:
                        last_step = max(last_step, cdr.step(record.data) or 0)
        except (McapError, EOFError, struct.error, ValueError) as err:  # the cut end
            stopped = f"{type(err).__name__} at byte {fh.tell()}: {err}"
        if not counts:
            raise BagError(f"{source}: no channel could be read ({stopped})")
        kept = sum(counts.values())
        for key, value in {**custom, **run_end_data(f"recovered after the writer died ({kept} messages kept)",
                                                     last_step + 1, planned)}.items():
            writer.set_custom_data(key, value)
    return counts, stopped
