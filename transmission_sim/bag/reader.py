"""Rosbag2 reader: topics, counts and decoded messages of a bag written by :mod:`.writer`.

Reads any rosbag2 directory rosbags can read (metadata.yaml + MCAP or sqlite3). Messages of the
simulator types are decoded with :func:`~transmission_sim.bag.typestore.typestore`; other types
are decoded from the definitions embedded in the bag.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from pathlib import Path
from types import TracebackType
from typing import Literal

try:
    from backports.zstd import ZstdError  # rosbags' chunk decompressor before Python 3.14
except ImportError:  # pragma: no cover - Python 3.14 has it in the standard library
    from compression.zstd import ZstdError
from mcap.exceptions import McapError
from mcap.reader import make_reader
from mcap.stream_reader import StreamReader, breakup_chunk
from rosbags.interfaces import Connection
from rosbags.rosbag2 import Reader
from rosbags.rosbag2.errors import ReaderError
from rosbags.typesys import Stores, get_types_from_idl, get_types_from_msg, get_typestore
from rosbags.typesys.store import Typestore

from transmission_sim.bag.errors import BagError
from transmission_sim.bag.typestore import TOPICS, typestore

__all__ = ["BagReader"]


def _corrupt_chunk(paths: Iterable[Path]) -> str | None:
    """The first chunk whose CRC-32 (or decompression) fails, named by file, number and offset;
    None if every chunk checks (or the file cannot be scanned)."""
    for path in paths:
        if Path(path).suffix != ".mcap":
            continue
        try:
            with open(path, "rb") as fh:
                summary = make_reader(fh).get_summary()
                chunks = summary.chunk_indexes if summary is not None else []
                for number, index in enumerate(chunks, 1):
                    fh.seek(index.chunk_start_offset)
                    chunk = next(iter(StreamReader(fh, skip_magic=True, emit_chunks=True).records))
                    try:
                        breakup_chunk(chunk, validate_crc=True)
                    except Exception as err:  # noqa: BLE001 - a CRC mismatch or a zstd error: either is the answer
                        return (f"{Path(path).name}: chunk {number} of {len(chunks)} at byte {index.chunk_start_offset}, "
                                f"log time {index.message_start_time} to {index.message_end_time} ns, is corrupt: "
                                f"{type(err).__name__}")
        except (OSError, McapError, StopIteration):
            return None
    return None


class BagReader:
    """Read a rosbag2 directory.

    Usage::

        with BagReader(path) as r:
            r.topics()                                   # {topic: (msgtype, count)}
            for topic, log_time_ns, msg in r.messages(["/driveline/state"]):
                ...

    ``__init__`` only checks that the directory and its ``metadata.yaml`` exist.
    """

    def __init__(self, path: Path | str) -> None:
        """Prepare a reader for the bag directory ``path``.

        Raises:
            BagError: ``path`` is not a directory or has no ``metadata.yaml`` (an unfinished or
                not-a-bag directory).
        """
        self.path = Path(path)
        if not self.path.exists():
            raise BagError(f"{self.path}: bag directory does not exist")
        if not self.path.is_dir():
            raise BagError(f"{self.path}: not a bag directory (expected a rosbag2 directory)")
        if not (self.path / "metadata.yaml").is_file():
            raise BagError(
                f"{self.path}: no metadata.yaml (not a rosbag2 bag, or its writer never finished)"
            )
        self._reader: Reader | None = None
        self._store: Typestore | None = None

    def open(self) -> None:
        """Open the bag.

        Raises:
            BagError: metadata.yaml or the storage file is invalid or missing.
        """
        if self._reader is not None:
            return
        reader = Reader(self.path)
        try:
            reader.open()
        except (ReaderError, OSError, KeyError, ValueError) as err:
            raise BagError(f"{self.path}: cannot open bag: {err}") from err
        self._reader = reader
        self._store = self._build_store(reader.connections)

    def close(self) -> None:
        """Close the bag (idempotent)."""
        reader, self._reader = self._reader, None
        if reader is not None:
            reader.close()

    def __enter__(self) -> BagReader:
        self.open()
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc_val: BaseException | None,
        exc_tb: TracebackType | None,
    ) -> Literal[False]:
        self.close()
        return False

    # -- queries -----------------------------------------------------------------------------

    def topics(self) -> dict[str, tuple[str, int]]:
        """Return ``{topic: (msgtype, message count)}``."""
        reader = self._require_open()
        out: dict[str, tuple[str, int]] = {}
        for conn in reader.connections:
            msgtype, count = out.get(conn.topic, (conn.msgtype, 0))
            out[conn.topic] = (msgtype, count + conn.msgcount)
        return out

    def count(self, topic: str) -> int:
        """Return the number of messages on ``topic``.

        Raises:
            BagError: ``topic`` is not in the bag.
        """
        topics = self.topics()
        if topic not in topics:
            raise BagError(self._unknown_topic(topic, topics))
        return topics[topic][1]

    @property
    def start_time_ns(self) -> int:
        """Log time of the first message (ns)."""
        return self._require_open().start_time

    @property
    def end_time_ns(self) -> int:
        """Log time just after the last message (ns): last log time + 1, as rosbags reports it."""
        return self._require_open().end_time

    @property
    def custom_data(self) -> dict[str, str]:
        """``custom_data`` of metadata.yaml (empty when absent)."""
        reader = self._require_open()
        return dict(reader.storage.metadata.custom or {})

    def messages(
        self, topics: Iterable[str] | None = None
    ) -> Iterator[tuple[str, int, object]]:
        """Yield ``(topic, log_time_ns, msg)`` in log-time order; ``msg`` is a rosbags object.

        Args:
            topics: Topics to read; ``None`` reads all.

        Raises:
            BagError: A requested topic is not in the bag, or a message does not decode.
        """
        for topic, time_ns, msgtype, raw in self.raw_messages(topics):
            assert self._store is not None
            try:
                msg = self._store.deserialize_cdr(raw, msgtype)
            except Exception as err:
                raise BagError(
                    f"{self.path}: topic {topic!r}: cannot decode {msgtype} at {time_ns} ns: {err}"
                ) from err
            yield topic, time_ns, msg

    def raw_messages(
        self, topics: Iterable[str] | None = None
    ) -> Iterator[tuple[str, int, str, bytes]]:
        """Yield ``(topic, log_time_ns, msgtype, cdr_bytes)`` in log-time order, undecoded.

        Raises:
            BagError: A requested topic is not in the bag.
        """
        reader = self._require_open()
        connections = self._select(reader, topics)
        try:
            for conn, time_ns, raw in reader.messages(connections=connections):
                yield conn.topic, time_ns, conn.msgtype, raw
        except (ReaderError, ZstdError) as err:  # ZstdError: a chunk whose compressed bytes are corrupt
            where = _corrupt_chunk(sorted(self.path.glob("*.mcap")))
            raise BagError(f"{self.path}: cannot read messages: {err}" + (f" ({where})" if where else "")) from err

    # -- helpers -----------------------------------------------------------------------------

    def _require_open(self) -> Reader:
        if self._reader is None:
            raise BagError(f"{self.path}: bag is not open (use open() or `with`)")
        return self._reader

    def _select(self, reader: Reader, topics: Iterable[str] | None) -> list[Connection]:
        if topics is None:
            return list(reader.connections)
        if isinstance(topics, str):
            topics = [topics]
        wanted = list(topics)
        present = self.topics()
        for topic in wanted:
            if topic not in present:
                raise BagError(self._unknown_topic(topic, present))
            expected = TOPICS.get(topic)
            if expected is not None and present[topic][0] != expected:  # the topic contract (DESIGN.md)
                raise BagError(f"{self.path}: topic {topic!r} has type {present[topic][0]!r}, expected {expected!r}")
        return [c for c in reader.connections if c.topic in wanted]

    def _unknown_topic(self, topic: str, present: dict[str, tuple[str, int]]) -> str:
        names = ", ".join(sorted(present)) or "none"
        return f"{self.path}: topic {topic!r} is not in the bag (topics: {names})"

    def _build_store(self, connections: list[Connection]) -> Typestore:
        store = typestore()
        missing = {c.msgtype: c for c in connections if c.msgtype not in store.fielddefs}
        if not missing:
            return store
        # Unknown types: decode from the definitions embedded in the bag, in a private store.
        own = get_typestore(Stores.ROS2_JAZZY)
        own.register({k: v for k, v in store.fielddefs.items() if k not in own.fielddefs})
        for msgtype, conn in missing.items():
            text = conn.msgdef.data
            try:
                if text.startswith("=" * 80 + "\nIDL: "):
                    own.register(get_types_from_idl(text))
                else:
                    own.register(get_types_from_msg(text, msgtype))
            except Exception as err:
                raise BagError(
                    f"{self.path}: topic {conn.topic!r}: cannot parse embedded definition of "
                    f"{msgtype}: {err}"
                ) from err
        return own
