"""What /proc says about a process: state, CPU time, peak memory (Linux; no ROS).

Read by the launcher (run summary: CPU per step and peak RSS of each node, a stopped node) and by
the integrator (/diagnostics: each node's CPU share of the exchange step over the last second).
"""

from __future__ import annotations

import os
from pathlib import Path

__all__ = ["CpuWindow", "cpu_time_s", "peak_rss_mb", "proc_stat"]


def proc_stat(pid: int) -> list[str] | None:
    """The fields of /proc/PID/stat after the command name (state first); None once it is gone."""
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    except (OSError, IndexError):
        return None


def cpu_time_s(pid: int) -> float | None:
    """CPU time (user + system, s) of a live process so far, every thread; None once it is gone.
    Includes its start-up (imports, JIT cache load), about a second: per-step figures from a short
    run are high."""
    fields = proc_stat(pid)
    return None if fields is None else (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def peak_rss_mb(pid: int) -> float | None:
    """Peak resident set size (VmHWM) of a live process, MB; None once it is gone."""
    try:
        for line in Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) / 1024.0
    except OSError:
        return None
    return None


class CpuWindow:
    """CPU time per exchange step of named processes between two calls of :meth:`sample`.

    ``headroom`` of a node = 1 - its CPU per step / the step period: the share of each step it
    leaves free (negative: it needs more than one CPU to keep up). Clock ticks are 10 ms, so a
    window of about a second resolves shares to about 1 %.
    """

    def __init__(self, pids: dict[str, int], period_s: float) -> None:
        self.pids = dict(pids)
        self.period_s = float(period_s)
        self._last: dict[str, tuple[float, int]] = {}

    def sample(self, steps: int) -> dict[str, float]:
        """``cpu_per_step_ms <node>`` and ``headroom <node>`` since the previous call (after
        ``steps`` steps in all); empty for a node at its first sample or gone."""
        out: dict[str, float] = {}
        for name, pid in self.pids.items():
            cpu = cpu_time_s(pid)
            if cpu is None:
                continue
            last = self._last.get(name)
            self._last[name] = (cpu, steps)
            if last is None or steps <= last[1]:
                continue
            per_step_s = (cpu - last[0]) / (steps - last[1])
            out[f"cpu_per_step_ms {name}"] = round(per_step_s * 1e3, 4)
            out[f"headroom {name}"] = round(1.0 - per_step_s / self.period_s, 3)
        return out
