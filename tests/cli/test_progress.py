"""Long work shows a progress line on stderr, on a terminal only, off with --quiet (issue 12)."""

from __future__ import annotations

import io
import os
import pty
import subprocess
import sys
from pathlib import Path

from transmission_sim.progress import DELAY_S, Progress

ROOT = Path(__file__).resolve().parents[2]


class _Tty(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_the_line_gives_sim_time_rate_and_time_left_after_the_delay():
    now = [0.0]
    out = _Tty()
    bar = Progress("simulate", 10.0, stream=out, clock=lambda: now[0])
    now[0] = DELAY_S - 0.1
    bar.update(1.0)
    assert out.getvalue() == ""  # short work shows nothing
    now[0] = 4.0
    bar.update(2.0)  # 2 s of sim time in 4 s: 0.5 x real time, 8 s of sim time left = 16 s
    assert out.getvalue() == "\rsimulate: 2.000 of 10.000 s sim time, 0.50 x real time, 16 s left"
    now[0] = 4.1
    bar.update(2.1)  # redrawn at most every REDRAW_S
    assert out.getvalue().count("\r") == 1
    bar.close()
    assert out.getvalue().endswith("\r" + " " * len("simulate: 2.000 of 10.000 s sim time, 0.50 x real time, 16 s left") + "\r")


def test_counted_work_and_no_line_off_a_terminal_or_when_quiet():
    now = [0.0]
    out = _Tty()
    bar = Progress("report", 8, stream=out, clock=lambda: now[0], unit="figures")
    now[0] = 3.0
    bar.update(2)  # 2 figures in 3 s: 6 left take 9 s
    assert out.getvalue() == "\rreport: 2 of 8 figures, 9 s left"
    pipe = io.StringIO()
    for bar in (Progress("simulate", 10.0, stream=pipe, clock=lambda: now[0]),
                Progress("simulate", 10.0, stream=_Tty(), enabled=False, clock=lambda: now[0])):
        now[0] = 0.0
        bar.t0 = 0.0
        now[0] = 5.0
        bar.update(5.0)
        assert bar.enabled is False
    assert pipe.getvalue() == ""


def _simulate_on_a_terminal(tmp_path: Path, duration_s: float, *extra: str) -> tuple[int, str]:
    """``simulate`` of ``duration_s`` of the DCT with its stderr on a pseudo-terminal; the exit
    code and what the terminal showed."""
    main, child = pty.openpty()
    proc = subprocess.Popen([sys.executable, "-m", "transmission_sim.cli", "simulate",
                             str(ROOT / "config" / "scenarios" / "dct_upshift_1_to_4.yaml"), "--duration", str(duration_s),
                             "--out", str(tmp_path / f"bag{len(extra)}"), *extra],
                            stdout=subprocess.DEVNULL, stderr=child, cwd=ROOT)  # fmt: skip
    os.close(child)
    shown = b""
    while True:
        try:
            chunk = os.read(main, 4096)
        except OSError:  # EIO: the child closed the terminal
            break
        if not chunk:
            break
        shown += chunk
    os.close(main)
    return proc.wait(timeout=300), shown.decode(errors="replace")


def test_simulate_shows_progress_on_a_terminal_and_not_with_quiet(tmp_path):
    rc, shown = _simulate_on_a_terminal(tmp_path, 10.0)  # > 3 s of wall time on the fastest machines of this kind
    assert rc == 0
    assert "simulate: " in shown and " of 10.000 s sim time" in shown and "x real time" in shown, shown
    rc, shown = _simulate_on_a_terminal(tmp_path, 4.0, "--quiet")
    assert rc == 0 and "s sim time" not in shown, shown
