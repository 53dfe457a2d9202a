"""Rosbag2 writer: one directory with ``metadata.yaml`` (version 9) and one zstd-chunked MCAP.

Built on rosbags' own rosbag2 :class:`rosbags.rosbag2.Writer` with ``StoragePlugin.MCAP`` and
``CompressionMode.STORAGE`` (the MCAP chunks are zstd-compressed, about 1 MiB of uncompressed
records each; the file itself is not compressed). Schemas (encoding ``ros2msg``, dependencies
concatenated) and channels (message encoding ``cdr``, ``offered_qos_profiles`` in the channel
metadata) are embedded, so ``ros2 bag info``, Foxglove, rosbags and the ``mcap`` library read the
bag without this package. ``metadata.yaml`` carries version 9, message counts, duration, starting
time, QoS profiles, ``type_description_hash`` (RIHS01) and ``custom_data``.

Layout: ``<path>/metadata.yaml`` and ``<path>/<path.name>.mcap`` (the name rosbags gives the
storage file; rosbag2 itself would write ``<path.name>_0.mcap``; readers take the name from
``metadata.yaml``).

Crash safety: ``metadata.yaml`` is written only by :meth:`BagWriter.finalize`, last, through a
temporary file renamed into place. A writer that never finishes leaves a directory without
``metadata.yaml``: rosbag2, rosbags and :class:`~transmission_sim.bag.reader.BagReader` refuse it.
Its ``.mcap`` has no summary section but its completed chunks can still be recovered with
``mcap recover`` or ``ros2 bag reindex``.

Signals: :meth:`BagWriter.finalize` is idempotent and may be called from a signal handler
(SIGINT/SIGTERM in the recorder). If the handler interrupts a :meth:`~BagWriter.write` (or
``add_topic`` / ``set_custom_data``) of the same thread, finalizing is deferred until that call
returns, so a record is never cut in half.
Writes from other threads are serialized with finalize by a lock. After finalize, further writes
raise :class:`BagError`.
"""

from __future__ import annotations

import contextlib
import re
import struct
import threading
from binascii import crc32
from collections.abc import Iterator
from io import BytesIO
from pathlib import Path
from types import TracebackType
from typing import Final, Literal

from rosbags.interfaces import Connection, ConnectionExtRosbag2, Qos, QosDurability, QosHistory, QosLiveliness
from rosbags.interfaces import QosReliability, QosTime
from rosbags.rosbag2 import CompressionFormat, CompressionMode, StoragePlugin, Writer
from rosbags.rosbag2.errors import WriterError
from rosbags.rosbag2.storage_mcap import Channel, McapWriter, write_channel, write_string

from transmission_sim.bag.errors import BagError
from transmission_sim.bag.typestore import TOPIC_DEPTH, TOPICS, message_definition, type_hash, typestore

__all__ = ["BagWriter", "DEFAULT_QOS", "METADATA_VERSION"]

METADATA_VERSION: Final = 9
"""rosbag2 metadata.yaml version written."""

_INFINITE: Final = QosTime(sec=9223372036, nsec=854775807)  # RMW_DURATION_INFINITE

DEFAULT_QOS: Final = Qos(
    history=QosHistory.KEEP_LAST,
    depth=10,
    reliability=QosReliability.RELIABLE,
    durability=QosDurability.VOLATILE,
    deadline=_INFINITE,
    lifespan=_INFINITE,
    liveliness=QosLiveliness.AUTOMATIC,
    liveliness_lease_duration=_INFINITE,
    avoid_ros_namespace_conventions=False,
)
"""Offered QoS recorded for a topic that is not a simulator topic, unless :meth:`BagWriter.add_topic`
is given one (the rclpy publisher default: reliable, volatile, keep last 10)."""

ROS_DISTRO: Final = "jazzy"
"""``ros_distro`` of metadata.yaml and of the MCAP ``rosbag2`` metadata record, as rosbag2 writes
it (rosbags writes ``rosbags``)."""


def offered_qos(topic: str) -> Qos:
    """The QoS the simulator's publishers of ``topic`` offer (:data:`DEFAULT_QOS` with the topic's
    history depth, :data:`~transmission_sim.bag.typestore.TOPIC_DEPTH`); :data:`DEFAULT_QOS` for
    any other topic."""
    if topic not in TOPIC_DEPTH:
        return DEFAULT_QOS
    return DEFAULT_QOS._replace(depth=TOPIC_DEPTH[topic])  # a NamedTuple


_CHUNK_CRC_OFFSET: Final = 1 + 8 + 24
"""Bytes from a Chunk record's start to its uncompressed_crc: opcode, record length, message start
and end time, uncompressed size (MCAP specification, Chunk op 0x06)."""


_MESSAGE_HEAD: Final = struct.Struct("<BQHIQQ")
"""A Message record up to its data: opcode 0x05, record length, channel id, sequence (0, as
rosbags), log time, publish time (MCAP specification, Message op 0x05)."""

_CHUNK_BYTES: Final = 2**20
"""A chunk is closed once its uncompressed records pass this size (as rosbags)."""


class _CrcMcapWriter(McapWriter):
    """rosbags' MCAP storage, with each chunk's CRC-32 of its uncompressed records written (rosbags
    writes 0, "not computed", so a corrupt chunk went unnoticed by every reader), and a message
    written with one struct pack (the same bytes as rosbags' record by record writes, issue 13)."""

    def write(self, connection: Connection, timestamp: int, data: bytes | memoryview) -> None:
        chunk, cid = self.chunk, connection.id
        self.message_start_time = min(timestamp, self.message_start_time)
        self.message_end_time = max(timestamp, self.message_end_time)
        self.channel_stats[cid] += 1
        chunk.message_start_time = min(timestamp, chunk.message_start_time)
        chunk.message_end_time = max(timestamp, chunk.message_end_time)
        bio = chunk.bio
        offset = bio.tell()
        chunk.msgs[cid].append((timestamp, offset))
        bio.write(_MESSAGE_HEAD.pack(0x05, 22 + len(data), cid, 0, timestamp, timestamp))
        bio.write(data)
        if offset + 31 + len(data) > _CHUNK_BYTES:
            self.close_chunk()

    def close_chunk(self) -> None:
        records = self.chunk.bio.getvalue()
        start = self.bio.tell()
        super().close_chunk()
        end = self.bio.tell()
        self.bio.seek(start + _CHUNK_CRC_OFFSET)
        self.bio.write(struct.pack("<I", crc32(records)))
        self.bio.seek(end)


    def add_connection(self, connection: Connection, offered_qos_profiles: str) -> None:
        """As rosbags, plus the channel metadata ``topic_type_hash`` (RIHS01) that rosbag2's MCAP
        storage writes next to ``offered_qos_profiles``."""
        metadata = BytesIO()  # a map<string, string> (MCAP Channel op 0x04), its length written by write_channel
        entries = [("offered_qos_profiles", offered_qos_profiles)]
        entries += [("topic_type_hash", connection.digest)] if connection.digest else []
        for key, value in entries:
            write_string(metadata, key)
            write_string(metadata, value)
        ext = connection.ext
        assert isinstance(ext, ConnectionExtRosbag2)
        self.channels.append(Channel(connection.id, connection.msgtype, connection.topic, ext.serialization_format,
                                     metadata.getvalue()))
        self.channel_stats[connection.id] = 0
        write_channel(self.chunk.bio, self.channels[-1], self.schemas)

    def close(self, version: int, metadata: str) -> None:
        super().close(version, _rosbag2_distro(metadata))


def _rosbag2_distro(metadata: str) -> str:
    """rosbags' metadata YAML with rosbag2's ``ros_distro`` (:data:`ROS_DISTRO`)."""
    return _ROSBAGS_DISTRO.sub(rf"\1ros_distro: {ROS_DISTRO}", metadata)


_ROSBAGS_DISTRO: Final = re.compile(r"^( *)ros_distro: rosbags$", re.MULTILINE)


class _Writer(Writer):
    STORAGE_PLUGINS = {**Writer.STORAGE_PLUGINS, StoragePlugin.MCAP: _CrcMcapWriter}

    def write(self, connection: Connection, timestamp: int, data: bytes | memoryview) -> None:
        """As rosbags (STORAGE compression), without its list search of the connection: BagWriter
        passes only connections it added."""
        assert self.storage is not None
        self.storage.write(connection, timestamp, data)
        self.counts[connection.id] += 1
        self.min_timestamp = min(timestamp, self.min_timestamp)
        self.max_timestamp = max(timestamp, self.max_timestamp)

    def close(self) -> None:
        """As rosbags, with ``ros_distro`` :data:`ROS_DISTRO` in metadata.yaml too."""
        super().close()
        text = self.metapath.read_text("utf8")
        tmp = self.metapath.with_suffix(".yaml.tmp")
        tmp.write_text(_rosbag2_distro(text), "utf8")
        tmp.replace(self.metapath)


class BagWriter:
    """Write a rosbag2 directory; never overwrites an existing path.

    Usage::

        with BagWriter(path) as w:
            w.add_topic("/clock")                       # msgtype defaults to TOPICS[topic]
            w.write("/clock", log_time_ns, cdr_bytes)   # raw CDR, e.g. from a raw subscription
            w.write_message("/clock", log_time_ns, msg) # or a rosbags message object

    ``__init__`` only checks the path; :meth:`open` (or ``with``) creates the directory.
    Leaving the ``with`` block finalizes the bag, also when an exception is raised, so that what
    was recorded up to the error stays readable.
    """

    def __init__(self, path: Path | str) -> None:
        """Prepare a writer for ``path`` (a directory that must not exist).

        Raises:
            BagError: ``path`` exists.
        """
        self.path = Path(path)
        if self.path.exists():
            raise BagError(f"{self.path}: exists already, not overwriting")
        self._store = typestore()
        self._writer: Writer | None = None
        self._connections: dict[str, Connection] = {}
        self._msgtypes: dict[str, str] = {}
        self._counts: dict[str, int] = {}
        self._custom_data: dict[str, str] = {}
        self._lock = threading.RLock()
        self._in_write = 0
        self._write_thread: int | None = None
        self._finalize_pending = False
        self._finalized = False

    # -- lifecycle -------------------------------------------------------------------------

    def open(self) -> None:
        """Create the directory and the ``.mcap`` file.

        Raises:
            BagError: The path exists by now, cannot be created, or the writer was opened before.
        """
        with self._lock:
            if self._writer is not None or self._finalized:
                raise BagError(f"{self.path}: writer already opened")
            try:
                writer = _Writer(
                    self.path, version=METADATA_VERSION, storage_plugin=StoragePlugin.MCAP
                )
                writer.set_compression(CompressionMode.STORAGE, CompressionFormat.ZSTD)
                for key, value in self._custom_data.items():
                    writer.set_custom_data(key, value)
                writer.open()
            except (WriterError, OSError) as err:
                raise BagError(f"{self.path}: cannot create bag: {err}") from err
            self._writer = writer

    def finalize(self) -> None:
        """Close the ``.mcap`` (summary, indexes) and write ``metadata.yaml``.

        Idempotent; safe to call from a signal handler (see the module docstring). A writer that
        was never opened is left untouched (nothing exists on disk).

        Raises:
            BagError: Closing the storage failed.
        """
        if self._in_write and self._write_thread == threading.get_ident():
            # Re-entered from a signal handler while this thread is inside write(): defer.
            self._finalize_pending = True
            return
        with self._lock:  # another thread's write() finishes first
            if self._in_write:
                self._finalize_pending = True
                return
            self._finalize_locked()

    def _finalize_locked(self) -> None:
        if self._finalized:
            return
        self._finalized = True
        writer, self._writer = self._writer, None
        if writer is None:
            return
        try:
            writer.close()
        except Exception as err:
            raise BagError(f"{self.path}: cannot finalize bag: {err}") from err

    close = finalize

    @property
    def finalized(self) -> bool:
        """True once :meth:`finalize` has run (``metadata.yaml`` is written)."""
        return self._finalized

    def __enter__(self) -> BagWriter:
        self.open()
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc_val: BaseException | None,
        exc_tb: TracebackType | None,
    ) -> Literal[False]:
        self.finalize()
        return False

    # -- topics and metadata -----------------------------------------------------------------

    def set_custom_data(self, key: str, value: str) -> None:
        """Store ``key: value`` under ``custom_data`` in ``metadata.yaml``.

        Raises:
            BagError: The bag is finalized, or key/value are not strings.
        """
        if not isinstance(key, str) or not isinstance(value, str):
            raise BagError(f"{self.path}: custom_data key and value must be str, got {key!r}")
        with self._busy():
            if self._finalized:
                raise BagError(f"{self.path}: bag is finalized, cannot set custom_data {key!r}")
            self._custom_data[key] = value
            if self._writer is not None:
                self._writer.set_custom_data(key, value)

    def add_topic(self, topic: str, msgtype: str | None = None, qos: Qos | None = None) -> None:
        """Register ``topic`` with ``msgtype`` (default :data:`TOPICS` ``[topic]``).

        Adding a topic again with the same type is a no-op.

        Raises:
            BagError: Not open, finalized, the type is unknown, or the topic was added with
                another type.
        """
        with self._busy():
            writer = self._require_open(topic)
            if msgtype is None:
                if topic not in TOPICS:
                    raise BagError(
                        f"{self.path}: topic {topic!r} is not one of the simulator topics; "
                        "give its msgtype"
                    )
                msgtype = TOPICS[topic]
            if topic in self._msgtypes:
                if self._msgtypes[topic] != msgtype:
                    raise BagError(
                        f"{self.path}: topic {topic!r} already added with type "
                        f"{self._msgtypes[topic]!r}, not {msgtype!r}"
                    )
                return
            if msgtype not in self._store.fielddefs:
                raise BagError(f"{self.path}: topic {topic!r}: unknown message type {msgtype!r}")
            try:
                conn = writer.add_connection(
                    topic,
                    msgtype,
                    msgdef=message_definition(msgtype),
                    rihs01=type_hash(msgtype),
                    serialization_format="cdr",
                    offered_qos_profiles=[qos or offered_qos(topic)],
                )
            except WriterError as err:
                raise BagError(f"{self.path}: topic {topic!r}: {err}") from err
            self._connections[topic] = conn
            self._msgtypes[topic] = msgtype
            self._counts[topic] = 0

    def topics(self) -> dict[str, str]:
        """Return ``{topic: msgtype}`` of the topics added so far."""
        return dict(self._msgtypes)

    def count(self, topic: str) -> int:
        """Return the number of messages written on ``topic``.

        Raises:
            BagError: ``topic`` was not added.
        """
        if topic not in self._counts:
            raise BagError(f"{self.path}: topic {topic!r} was not added")
        return self._counts[topic]

    # -- writing -----------------------------------------------------------------------------

    def write(self, topic: str, log_time_ns: int, cdr_bytes: bytes | bytearray | memoryview) -> None:
        """Write one serialized (CDR, with encapsulation header) message.

        Args:
            topic: A topic added with :meth:`add_topic`.
            log_time_ns: Log time (ns); the recorder passes the sim time of the step.
            cdr_bytes: The message exactly as serialized by rclpy / rosbags.

        Raises:
            BagError: Topic not added, bag not open or finalized, or a negative time.
        """
        self._lock.acquire()  # as _busy(), spelled out: this runs for every message
        self._write_thread = threading.get_ident()
        self._in_write += 1
        try:
            writer = self._require_open(topic)
            conn = self._connections.get(topic)
            if conn is None:
                raise BagError(f"{self.path}: topic {topic!r} was not added (add_topic first)")
            time_ns = int(log_time_ns)
            if time_ns < 0:
                raise BagError(f"{self.path}: topic {topic!r}: negative log time {time_ns} ns")
            data = cdr_bytes if isinstance(cdr_bytes, bytes) else bytes(cdr_bytes)
            try:
                writer.write(conn, time_ns, data)
            except (WriterError, OSError) as err:
                raise BagError(f"{self.path}: topic {topic!r}: write failed: {err}") from err
            self._counts[topic] += 1
        finally:
            self._in_write -= 1
            if self._finalize_pending and not self._in_write:
                self._finalize_pending = False
                self._finalize_locked()
            self._lock.release()

    def write_message(self, topic: str, log_time_ns: int, msg: object) -> None:
        """Serialize the rosbags message object ``msg`` to CDR and :meth:`write` it.

        Raises:
            BagError: As :meth:`write`, or ``msg`` does not match the topic's type.
        """
        msgtype = self._msgtypes.get(topic)
        if msgtype is None:
            raise BagError(f"{self.path}: topic {topic!r} was not added (add_topic first)")
        got = getattr(msg, "__msgtype__", None)
        if got != msgtype:
            raise BagError(f"{self.path}: topic {topic!r} has type {msgtype!r}, message is {got!r}")
        try:
            data = self._store.serialize_cdr(msg, msgtype)
        except Exception as err:
            raise BagError(f"{self.path}: topic {topic!r}: cannot serialize {msgtype}: {err}") from err
        self.write(topic, log_time_ns, bytes(data))

    @contextlib.contextmanager
    def _busy(self) -> Iterator[None]:
        """Hold the lock and mark this thread busy; run a deferred finalize on the way out."""
        with self._lock:
            self._write_thread = threading.get_ident()
            self._in_write += 1
            try:
                yield
            finally:
                self._in_write -= 1
                if self._finalize_pending and not self._in_write:
                    self._finalize_pending = False
                    self._finalize_locked()

    def _require_open(self, topic: str) -> Writer:
        if self._finalized:
            raise BagError(f"{self.path}: bag is finalized, cannot use topic {topic!r}")
        if self._writer is None:
            raise BagError(f"{self.path}: bag is not open (use open() or `with`)")
        return self._writer
