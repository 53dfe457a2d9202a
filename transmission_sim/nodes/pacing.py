"""Wall-clock pacing of the integrator in realtime mode (hardware-in-the-loop surrogate).

Pure Python, no ROS: absolute deadlines on the monotonic clock, the late-step policy, and the
counters reported on /diagnostics and in the run summary.

Step k is due at ``t0 + k * period_s``. Jitter of step k = its actual start minus its deadline
(>= 0 when the pacer waits correctly). A step *overruns* when it ends after the deadline of step
k + 1. Policies for a late start:

- ``catch_up`` (default): keep every absolute deadline; late steps run back to back until the
  run is on schedule again, so the sim time never drifts from the wall clock for long.
- ``drop``: when a step starts more than one period late, re-anchor the schedule at that start:
  the missed deadlines are dropped (counted in ``dropped_deadlines``) and the sim time falls
  behind the wall clock by that much for the rest of the run.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Literal

import numpy as np

DEFAULT_RT_PRIORITY = 50
"""Realtime: SCHED_FIFO priority asked for the integrator (0: normal scheduling). Without it the
other four processes take its core often enough to make most 1 ms steps late on 2 CPUs
(benchmark realtime, default scenario: overruns 73 % at priority 0)."""

REALTIME_REQUEST_EVERY = 10
"""Realtime: the integrator asks for inputs every this many steps, not every step: each request
makes a source publish the steps up to ``REALTIME_LEAD_STEPS`` ahead of it, so a source wakes once
per 10 steps and publishes 10 messages (a wake-up per step cost each source about 0.2 ms of CPU per
1 ms step, issue 13)."""

REALTIME_LEAD_STEPS = 30
"""Realtime: the schedule-driven sources publish this many steps ahead of the request (30 ms at 1 ms),
more than the request interval plus their batching pause plus the DDS hop, so that step k finds
its own inputs."""


def realtime_source_parameters() -> dict[str, float | int]:
    """ROS parameters of engine_excitation and tcu_replay in a realtime run (launcher and launch file)."""
    return {"batch_pause_s": 0.001, "lead_steps": REALTIME_LEAD_STEPS}


Policy = Literal["catch_up", "drop"]
POLICIES = ("catch_up", "drop")


@dataclass(frozen=True)
class PacingSummary:
    steps: int
    real_time_factor: float  # sim time / wall time from the first deadline to the end of the last step
    overruns: int
    dropped_deadlines: int
    jitter_p50_ms: float
    jitter_p99_ms: float
    jitter_max_ms: float
    step_p99_ms: float = 0.0  # duration of a step (start -> end), 99th percentile
    step_max_ms: float = 0.0


class RealtimePacer:
    """Deadlines and counters for ``n_steps`` steps of ``period_s`` under ``policy``."""

    def __init__(self, period_s: float, n_steps: int, policy: Policy = "catch_up") -> None:
        if policy not in POLICIES:
            raise ValueError(f"late-step policy {policy!r}: expected one of {', '.join(POLICIES)}")
        self.period_s = float(period_s)
        self.policy = policy
        self._jitter = np.zeros(max(n_steps, 1))
        self._busy = np.zeros(max(n_steps, 1))
        self._begin = 0.0
        self._t0 = 0.0
        self._first = 0.0
        self._last_end = 0.0
        self.steps = 0
        self.overruns = 0
        self.dropped_deadlines = 0

    def start(self, now: float) -> None:
        self._t0 = self._first = self._last_end = now

    def deadline(self, k: int) -> float:
        return self._t0 + k * self.period_s

    def begin_step(self, k: int, now: float) -> None:
        late = now - self.deadline(k)
        if self.policy == "drop" and late > self.period_s:
            missed = int(late // self.period_s)
            self.dropped_deadlines += missed
            self._t0 += missed * self.period_s
            late = now - self.deadline(k)
        self._jitter[k] = max(late, 0.0)
        self._begin = now

    def end_step(self, k: int, now: float) -> None:
        self._busy[k] = now - self._begin
        if now > self.deadline(k + 1):
            self.overruns += 1
        self.steps = k + 1
        self._last_end = now

    def summary(self) -> PacingSummary:
        j = self._jitter[: self.steps] * 1e3
        wall = self._last_end - self._first
        p50, p99, jmax = (np.percentile(j, 50), np.percentile(j, 99), j.max()) if self.steps else (0.0, 0.0, 0.0)
        busy = self._busy[: self.steps] * 1e3
        b99, bmax = (np.percentile(busy, 99), busy.max()) if self.steps else (0.0, 0.0)
        return PacingSummary(self.steps, self.steps * self.period_s / wall if wall > 0 else 0.0, self.overruns,
                             self.dropped_deadlines, float(p50), float(p99), float(jmax), float(b99), float(bmax))


def take_input(queue: dict[int, Any], k: int, any_step: bool) -> Any | None:
    """The message realtime step ``k`` takes from ``queue`` (step -> message), or None (hold).

    Schedule-driven sources publish ahead (``lead_steps``): the newest message of a step <= k is
    taken and every message of a step <= k removed; later steps stay queued for their own step.
    ``any_step`` (an external TCU, whose step numbers are its own): the newest message, whatever
    its step, and the queue is emptied.
    """
    if not queue:
        return None
    if any_step:
        msg = queue[max(queue)]
        queue.clear()
        return msg
    due = [s for s in queue if s <= k]
    if not due:
        return None
    msg = queue[max(due)]
    for s in due:
        del queue[s]
    return msg


def steps_to_publish(published: int, clock_step: int, lead_steps: int, n_steps: int) -> range:
    """Steps a schedule-driven source publishes on /clock = ``clock_step``: those after the newest
    one published (``published``) up to ``clock_step + lead_steps``, within the run's ``n_steps``."""
    return range(max(published + 1, clock_step), min(clock_step + lead_steps, n_steps - 1) + 1)
