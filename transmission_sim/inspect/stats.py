"""Inter-arrival statistics of a topic (``hz``, and the rate column of ``topics``). Pure.

Arrival times are wall-clock monotonic (ns). When the message carries a sim-time stamp
(a ``std_msgs/Header`` or ``builtin_interfaces/Time`` as its first field, read from the CDR bytes
without deserializing), the same window also gives the sim-time rate and the real-time factor
(sim-time span / wall-time span), which tells a lockstep run (rate set by the machine) from a
paced one.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass

from transmission_sim.bag.cdr import stamp_ns as cdr_stamp_ns

__all__ = ["RateMeter", "RateStats", "cdr_stamp_ns"]

_NS = 1_000_000_000


@dataclass(frozen=True)
class RateStats:
    """Statistics over the current window; periods in seconds, rates in Hz."""

    count: int                 # messages received in total
    window: int                # inter-arrival intervals in the window
    rate_hz: float             # 1 / mean inter-arrival (wall clock)
    min_s: float
    max_s: float
    std_s: float
    sim_rate_hz: float | None  # 1 / mean stamp increment, when stamps are known
    real_time_factor: float | None  # sim-time span / wall-time span over the window

    def to_text(self) -> str:
        text = (f"rate {self.rate_hz:.2f} Hz  min {self.min_s:.6f} s  max {self.max_s:.6f} s  "
                f"std {self.std_s:.6f} s  window {self.window}")
        if self.sim_rate_hz is not None and self.real_time_factor is not None:
            text += f"  | sim-time rate {self.sim_rate_hz:.2f} Hz  real-time factor {self.real_time_factor:.3f}"
        return text

    def to_dict(self) -> dict[str, float | int | None]:
        return dict(self.__dict__)


class RateMeter:
    """Keeps the last ``window`` + 1 arrivals (wall ns, stamp ns or None)."""

    def __init__(self, window: int = 10_000) -> None:
        if window < 1:
            raise ValueError(f"--window {window}: must be >= 1")
        self._arrivals: deque[tuple[int, int | None]] = deque(maxlen=window + 1)
        self.count = 0

    def add(self, wall_ns: int, stamp_ns: int | None = None) -> None:
        self._arrivals.append((int(wall_ns), stamp_ns))
        self.count += 1

    def stats(self) -> RateStats | None:
        """Statistics of the window; None before two messages have arrived."""
        if len(self._arrivals) < 2:
            return None
        walls = [a[0] for a in self._arrivals]
        deltas = [(b - a) / _NS for a, b in zip(walls, walls[1:])]
        n = len(deltas)
        mean = sum(deltas) / n
        std = math.sqrt(sum((d - mean) ** 2 for d in deltas) / n)
        span_wall = (walls[-1] - walls[0]) / _NS
        stamps = [a[1] for a in self._arrivals]
        sim_rate = rtf = None
        if all(s is not None for s in stamps):
            span_sim = (stamps[-1] - stamps[0]) / _NS  # type: ignore[operator]
            if span_sim > 0:
                sim_rate = n / span_sim
                rtf = span_sim / span_wall if span_wall > 0 else math.inf
        return RateStats(count=self.count, window=n, rate_hz=(1.0 / mean) if mean > 0 else math.inf,
                         min_s=min(deltas), max_s=max(deltas), std_s=std,
                         sim_rate_hz=sim_rate, real_time_factor=rtf)
