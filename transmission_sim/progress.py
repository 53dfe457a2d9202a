"""A progress line on stderr for long work: sim time done, rate, time left.

    simulate: 12.300 of 31.000 s sim time, 1.21 x real time, 15 s left

Shown only on a terminal, only once the work has taken :data:`DELAY_S`, redrawn in place at most
:data:`REDRAW_S` apart, and erased when the work ends (the command's own summary follows). Off
with ``--quiet`` and whenever stderr is not a TTY (a pipe, a log file, CI), so scripted output
is unchanged.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable
from typing import TextIO

__all__ = ["DELAY_S", "REDRAW_S", "Progress"]

DELAY_S = 2.0
"""Work shorter than this shows no progress line."""

REDRAW_S = 0.25
"""Least wall time between two redraws."""


class Progress:
    """Progress of ``label`` towards ``total_s`` of sim time.

    Args:
        label: What is running (``simulate``, ``run``, ``report``).
        total_s: Sim time the work ends at (s), or the count of ``unit`` items.
        enabled: None (default): when ``stream`` is a TTY; False: never (``--quiet``).
        stream: Where the line goes (default ``sys.stderr``).
        clock: Wall clock (s), for tests.
        unit: ``"s sim time"`` (shows the real-time rate), or what is counted (``"figures"``).
    """

    def __init__(self, label: str, total_s: float, enabled: bool | None = None, stream: TextIO | None = None,
                 clock: Callable[[], float] = time.monotonic, unit: str = "s sim time") -> None:
        self.label = label
        self.total_s = float(total_s)
        self.unit = unit  # "s sim time" (with a real-time rate), or a count such as "figures"
        self.stream = sys.stderr if stream is None else stream
        self.enabled = _isatty(self.stream) if enabled is None else bool(enabled)
        self.clock = clock
        self.t0 = clock()
        self._drawn = 0  # characters on the line now
        self._next = self.t0 + DELAY_S

    def update(self, done_s: float) -> None:
        """Report ``done_s`` of sim time done; draws at most every :data:`REDRAW_S`."""
        if not self.enabled:
            return
        now = self.clock()
        if now < self._next:
            return
        self._next = now + REDRAW_S
        self._draw(self.line(done_s, now - self.t0))

    def line(self, done_s: float, wall_s: float) -> str:
        """The text for ``done_s`` of sim time after ``wall_s`` of wall time."""
        sim = self.unit == "s sim time"
        text = (f"{self.label}: {done_s:.3f} of {self.total_s:.3f} {self.unit}" if sim
                else f"{self.label}: {done_s:.0f} of {self.total_s:.0f} {self.unit}")
        if wall_s > 0 and done_s > 0:
            rate = done_s / wall_s  # sim seconds (or items) per wall second
            left = max(self.total_s - done_s, 0.0) / rate
            text += (f", {rate:.2f} x real time" if sim else "") + f", {left:.0f} s left"
        return text

    def close(self) -> None:
        """Erase the line, if one was drawn."""
        if self._drawn:
            self.stream.write("\r" + " " * self._drawn + "\r")
            self.stream.flush()
            self._drawn = 0

    def _draw(self, text: str) -> None:
        pad = max(self._drawn - len(text), 0)
        self.stream.write("\r" + text + " " * pad)
        self.stream.flush()
        self._drawn = len(text)

    def __enter__(self) -> Progress:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def _isatty(stream: TextIO) -> bool:
    try:
        return stream.isatty()
    except (AttributeError, ValueError):
        return False
