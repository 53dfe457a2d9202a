"""Hostile YAML input (issue 17, row 7): every case is refused with exit 2 and one line that names
the file (and line and column where the parser knows them), fast and in bounded memory."""

from __future__ import annotations

import resource
import subprocess
import sys
import time
from pathlib import Path

import pytest

from transmission_sim.model import ModelError, load_scenario
from transmission_sim.model.yamlio import MAX_YAML_BYTES, read_yaml

ROOT = Path(__file__).resolve().parents[2]
SCENARIO = ROOT / "config" / "scenarios" / "mt_rattle_3rd_overdrive.yaml"


def _cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "transmission_sim.cli", *args], capture_output=True, text=True,
                          cwd=ROOT, timeout=300)


def _one_line_error(res: subprocess.CompletedProcess) -> str:
    assert res.returncode == 2, res.stderr
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1, res.stderr
    return lines[0]


def test_duplicate_key_is_refused_naming_file_line_and_key(tmp_path):
    text = SCENARIO.read_text()
    assert "\nrun:\n" in text
    bad = tmp_path / "dup.yaml"
    # the same scenario with `duration_s` given twice under run: (PyYAML alone keeps the last one)
    bad.write_text(text.replace("\nrun:\n", "\nrun:\n  duration_s: 1.0\n", 1).replace("../models/", f"{SCENARIO.parent.parent}/models/"))
    line = next(i for i, t in enumerate(bad.read_text().splitlines(), 1) if t.strip().startswith("duration_s") and i > 1
                and "1.0" not in t)
    err = _one_line_error(_cli("validate", str(bad)))
    assert f"{bad}:{line}:" in err and "duplicate key 'duration_s'" in err


@pytest.mark.parametrize("text, line, col", [("a: 1\n\tb: 2\n", 2, 1), ("a: [1, 2\n", 2, 1), ("a: b: c\n", 1, 5)])
def test_syntax_errors_are_one_line_file_line_col(tmp_path, text, line, col):
    bad = tmp_path / "syntax.yaml"
    bad.write_text(text)
    err = _one_line_error(_cli("validate", str(bad)))
    assert err.startswith(f"transmission-sim: error: {bad}:{line}:{col}: invalid YAML: ")


def test_latin1_byte_names_the_file(tmp_path):
    bad = tmp_path / "latin1.yaml"
    bad.write_bytes(b"name: test\ndescription: caf\xe9\n")
    err = _one_line_error(_cli("validate", str(bad)))
    assert f"{bad}:2" in err and "not UTF-8" in err and "0xe9" in err


def test_alias_bomb_is_refused_fast_in_bounded_memory(tmp_path):
    # 9 levels of 9 aliases each: 9**9 = 387 million leaves once expanded
    lines = ['l0: &l0 ["lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol"]']
    lines += [f"l{i}: &l{i} [{', '.join([f'*l{i - 1}'] * 9)}]" for i in range(1, 9)]
    bad = tmp_path / "bomb.yaml"
    bad.write_text("\n".join(lines) + "\n")
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    t0 = time.monotonic()
    with pytest.raises(ModelError, match=r"bomb\.yaml:\d+:\d+: invalid YAML: expands to more than"):
        read_yaml(bad)
    assert time.monotonic() - t0 < 2.0
    assert resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before < 100 * 1024  # < 100 MB (kB units)


def test_self_referring_alias_is_refused(tmp_path):
    bad = tmp_path / "rec.yaml"
    bad.write_text("a: &x\n  b: *x\n")
    with pytest.raises(ModelError, match="refers to itself"):
        read_yaml(bad)


def test_oversized_file_is_refused_before_parsing(tmp_path):
    bad = tmp_path / "big.yaml"
    with bad.open("w") as fh:  # 50 MB of comments: PyYAML takes over a minute on it
        line = "#" + "x" * 1023 + "\n"
        for _ in range(50 * 1024):
            fh.write(line)
    assert bad.stat().st_size > MAX_YAML_BYTES
    t0 = time.monotonic()
    with pytest.raises(ModelError, match="larger than"):
        read_yaml(bad)
    assert time.monotonic() - t0 < 1.0


def test_validate_refuses_a_zero_stiffness_shaft():
    err = _one_line_error(_cli("validate", str(SCENARIO), "--set", "model.couplings.input_shaft.stiffness_nm_rad=0"))
    assert "zero-stiffness shaft" in err and "couplings[1]" in err


def test_duration_shorter_than_one_exchange_step_is_refused():
    with pytest.raises(ModelError, match=r"run\.duration_s: 0\.0004 s is shorter than one exchange step"):
        load_scenario(SCENARIO, overrides={"run.duration_s": 0.0004})
    err = _one_line_error(_cli("simulate", str(SCENARIO), "--out", "/nonexistent/never", "--duration", "0.0004"))
    assert "shorter than one exchange step" in err
