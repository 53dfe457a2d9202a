"""The ``sweep`` command: Ctrl-C loses nothing finished and the rerun resumes; study files; exit 2."""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import time
from pathlib import Path

from .conftest import ROOT, SCENARIO

C4 = "model.couplings.drag_unloaded.coefficient_nms_rad"


def _cmd(*args: str) -> list[str]:
    return [sys.executable, "-m", "transmission_sim.cli", "sweep", *args]


def _mtimes(out: Path) -> dict[str, int]:
    return {p.parent.name: p.stat().st_mtime_ns for p in (out / "points").glob("*/result.json")}


def test_ctrl_c_loses_nothing_finished_and_rerun_resumes(tmp_path):
    out = tmp_path / "sweep"
    args = _cmd(str(SCENARIO), "--set", f"{C4}=log:0.0112188:0.112188:8", "--set", "indices.skip_s=0.05",
                "--duration", "0.5", "--workers", "1", "--out", str(out))
    # SIGINT at its default in the child: a shell's background job (`... &`) starts with SIGINT
    # ignored, Python then installs no KeyboardInterrupt and the sweep rightly runs on
    proc = subprocess.Popen(args, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    deadline = time.monotonic() + 120
    while not _mtimes(out) and time.monotonic() < deadline and proc.poll() is None:
        time.sleep(0.05)
    assert proc.poll() is None, proc.communicate()
    proc.send_signal(signal.SIGINT)
    stdout, stderr = proc.communicate(timeout=60)
    assert proc.returncode == 130, stderr
    finished = _mtimes(out)
    assert 1 <= len(finished) < 8
    doc = json.loads((out / "results.json").read_text())
    statuses = [p["status"] for p in doc["points"]]
    assert statuses.count("ok") == len(finished) and statuses.count("pending") == 8 - len(finished)

    rerun = subprocess.run(args, cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert rerun.returncode == 0, rerun.stderr
    assert f"{len(finished)} reused" in rerun.stdout
    after = _mtimes(out)
    assert len(after) == 8
    for pid, mtime in finished.items():
        assert after[pid] == mtime
    doc = json.loads((out / "results.json").read_text())
    assert [p["status"] for p in doc["points"]] == ["ok"] * 8


def test_study_file_with_short_runs(tmp_path):
    out = tmp_path / "td4"
    result = subprocess.run(
        _cmd("--study", str(ROOT / "config" / "studies" / "seed004_td4_drag.yaml"), "--duration", "0.03",
             "--set", "indices.skip_s=0.01", "--workers", "2", "--out", str(out)),
        cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr
    doc = json.loads((out / "results.json").read_text())
    assert doc["counts"] == {"ok": 12, "failed": 0, "pending": 0}
    assert all(p["overrides"]["run.duration_s"] == 0.03 for p in doc["points"])
    assert all(p["overrides"]["indices.skip_s"] == 0.01 for p in doc["points"])
    assert "points" in result.stderr   # progress bar
    assert (out / "plots" / "overall_rattle_index_sqrt_w.png").is_file()


def test_several_studies_in_one_command_each_into_its_own_directory(tmp_path):
    studies = ROOT / "config" / "studies"
    result = subprocess.run(
        _cmd("--study", str(studies / "seed004_td4_drag.yaml"), "--study", str(studies / "seed004_drag_x_hysteresis.yaml"),
             "--duration", "0.02", "--set", "indices.skip_s=0.01", "--workers", "2", "--out", str(tmp_path / "both")),
        cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stderr
    a = json.loads((tmp_path / "both" / "seed004_td4_drag" / "results.json").read_text())
    b = json.loads((tmp_path / "both" / "seed004_drag_x_hysteresis" / "results.json").read_text())
    assert a["counts"]["ok"] == 12 and b["counts"]["ok"] == 30   # 12 T_D4 values; 6 x 5 grid
    assert a["name"] == "seed004_td4_drag" and b["name"] == "seed004_drag_x_hysteresis"


def test_bad_input_exits_2_with_one_line(tmp_path):
    cases = [
        (_cmd(str(SCENARIO), "--set", "engine.mean_torque_nm=0:1", "--out", str(tmp_path / "a")),
         "engine.mean_torque_nm=0:1"),
        (_cmd(str(SCENARIO), "--set", "model.couplings.nope.coefficient_nms_rad=1,2", "--out", str(tmp_path / "b")),
         "nope"),
        (_cmd(str(tmp_path / "missing.yaml"), "--set", "run.seed=1,2", "--out", str(tmp_path / "c")),
         "missing.yaml"),
        (_cmd("--study", str(tmp_path / "missing_study.yaml"), "--out", str(tmp_path / "d")),
         "missing_study.yaml"),
    ]
    for args, named in cases:
        result = subprocess.run(args, cwd=ROOT, capture_output=True, text=True, timeout=120)
        assert result.returncode == 2, (args, result.stderr)
        lines = result.stderr.strip().splitlines()
        assert len(lines) == 1 and named in lines[0], result.stderr
    assert not any((tmp_path / d).exists() for d in "abcd")
