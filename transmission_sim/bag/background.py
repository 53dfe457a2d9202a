"""A worker thread that builds, serializes and writes a :class:`BagWriter`'s messages, in order.

``simulate`` hands every message of a step over as ``(topic, log time, builder, arguments)``;
the thread calls ``builder(*arguments)`` and :meth:`BagWriter.write` (the builder returned CDR
bytes, :mod:`.encoders`) or :meth:`BagWriter.write_message` (a message object). The compiled kernel
releases the GIL while it integrates (``nogil``), so on two cores the message building, the CDR
serialization, the MCAP write and the zstd compression of step k run while step k + 1 integrates
(issue 13). One consumer keeps the order, so the bag is byte-for-byte the one written inline.

The queue is bounded: the producer waits when the writer falls behind, so memory stays flat.
An error in the thread (a bad message, a full disk, a housing estimator that refuses its forces)
stops the writing there: the thread drains the queue without writing, so the bag ends where it
would have ended written inline, and the error itself (same type) is raised in the producer by
its next :meth:`submit` or by :meth:`close`; :attr:`failed_step` names the step it belonged to.
:meth:`close` writes everything submitted before it returns, also after Ctrl-C in the producer,
so what was recorded is kept.
"""

from __future__ import annotations

import queue
import threading
from collections.abc import Callable, Iterable
from typing import Any

from transmission_sim.bag.writer import BagWriter

__all__ = ["BackgroundWriter"]

_STOP = object()


class BackgroundWriter:
    """Writes submitted messages to ``writer`` from one thread, in submission order."""

    def __init__(self, writer: BagWriter, max_queued: int = 64) -> None:
        self._writer = writer
        self._queue: queue.Queue[Any] = queue.Queue(maxsize=max_queued)
        self._error: BaseException | None = None
        self.failed_step: int | None = None
        """Exchange step of the first message that failed in the thread (None: none failed)."""
        self._thread = threading.Thread(target=self._work, name="bag-writer", daemon=True)
        self._thread.start()

    def submit(self, step: int, topic: str, log_time_ns: int, build: Callable[..., Any], *args: Any) -> None:
        """Queue ``build(*args)`` for ``topic`` at ``log_time_ns`` (a message of exchange step ``step``).

        Raises:
            Exception: The error of an earlier message that failed in the thread.
        """
        self._raise_pending()
        self._queue.put((step, topic, log_time_ns, build, args))

    def submit_many(self, step: int, make: Callable[..., Iterable[tuple[str, int, Any]]], *args: Any) -> None:
        """Queue ``make(*args)``, run in the thread, which returns or yields ``(topic, log time,
        message)`` to write in that order (a step's messages in one hand-over; work whose state must
        advance in step order, like the housing estimator's convolution). A generator's messages
        are written as they come, so one that fails leaves those before it written.

        Raises:
            Exception: The error of an earlier message that failed in the thread.
        """
        self._raise_pending()
        self._queue.put((step, None, 0, make, args))

    def close(self) -> None:
        """Write everything queued, stop the thread.

        Raises:
            Exception: The error of a message that failed in the thread.
        """
        if self._thread.is_alive():
            self._queue.put(_STOP)
            self._thread.join()
        self._raise_pending()

    def _raise_pending(self) -> None:
        err, self._error = self._error, None
        if err is not None:
            raise err

    def _work(self) -> None:
        while True:
            item = self._queue.get()
            if item is _STOP:
                return
            if self.failed_step is not None:
                continue  # keep draining so that the producer never blocks on a dead writer
            step, topic, time_ns, build, args = item
            try:
                for t, ns, msg in build(*args) if topic is None else ((topic, time_ns, build(*args)),):
                    if isinstance(msg, bytes):  # serialized already (bag.encoders)
                        self._writer.write(t, ns, msg)
                    else:
                        self._writer.write_message(t, ns, msg)
            except BaseException as err:  # reported to the producer, the thread goes on draining
                self._error, self.failed_step = err, step
