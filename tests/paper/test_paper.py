"""``transmission-sim paper SEED``: the page writer and the seed 001 page end to end.

The page writer is checked on a hand-made page (escaping, counts, nothing left behind on a
failure); the seed 001 page is built with ``--quick`` and must carry the results its runs give,
among them the direction 001 Figure 15 reports (a stiffer support lowers the DTE)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from transmission_sim.paper import Comparison, NotReproduced, PaperError, SeedPage
from transmission_sim.paper import page as page_mod
from transmission_sim.paper.core import relative_difference

ROOT = Path(__file__).resolve().parents[2]


def _page() -> SeedPage:
    return SeedPage("009", "a <test> paper", (
        Comparison("Table 1", "speed (rpm)", "100", "110", relative_difference(110.0, 100.0), "predicted", "by | hand"),
        Comparison("Figure 2", "trend | slope", "rises", "rises", "same trend", "calibrated"),
    ), (NotReproduced("Figure 3", "a measurement"),), ("run it",), (), ("a note",))


def test_relative_difference_by_hand():
    assert relative_difference(110.0, 100.0) == "+10 %"
    assert relative_difference(99.0, 100.0) == "-1.0 %"
    assert relative_difference(1.0, 0.0) == "-"


def test_the_page_lists_every_result_escaped_and_counted(tmp_path, monkeypatch):
    monkeypatch.setitem(page_mod.SEEDS, "009", "fake")
    monkeypatch.setattr(page_mod, "_builder", lambda seed: (lambda work, quick: _page()))
    out, page, _ = page_mod.write_paper("009", tmp_path / "p")
    md = (out / "summary.md").read_text()
    assert "| Table 1 | speed (rpm) | 100 | 110 | +10 % | predicted |" in md
    assert "2 results compared (1 predicted, 1 calibrated), 1 not reproduced" in md
    assert "| Figure 2 | trend \\| slope |" in md and "**Figure 3**: a measurement" in md
    html = (out / "summary.html").read_text()
    assert "a &lt;test&gt; paper" in html and "<td class=\"calibrated\">calibrated</td>" in html
    data = json.loads((out / "comparisons.json").read_text())
    assert [c["item"] for c in data["comparisons"]] == ["Table 1", "Figure 2"]
    with pytest.raises(PaperError, match="already exists"):
        page_mod.write_paper("009", out)


def test_a_failed_build_leaves_nothing_that_looks_like_a_page(tmp_path, monkeypatch):
    def broken(work: Path, quick: bool) -> SeedPage:
        (work / "half.png").write_bytes(b"x")
        raise RuntimeError("a run failed")

    monkeypatch.setattr(page_mod, "_builder", lambda seed: broken)
    with pytest.raises(RuntimeError):
        page_mod.write_paper("001", tmp_path / "p")
    assert list(tmp_path.iterdir()) == []


def test_an_unknown_seed_is_refused_with_exit_code_2(tmp_path):
    res = subprocess.run([sys.executable, "-m", "transmission_sim.cli", "paper", "007", "--out", str(tmp_path / "p")],
                         capture_output=True, text=True, cwd=ROOT)
    assert res.returncode == 2 and "invalid choice: '007'" in res.stderr
    assert not (tmp_path / "p").exists()


@pytest.mark.slow
def test_seed_001_page_quick(tmp_path):
    res = subprocess.run([sys.executable, "-m", "transmission_sim.cli", "paper", "001", "--out", str(tmp_path / "p"),
                          "--quick"], capture_output=True, text=True, cwd=ROOT, timeout=900)
    assert res.returncode == 0, res.stderr
    data = json.loads((tmp_path / "p" / "comparisons.json").read_text())
    rows = {(c["item"], c["quantity"]): c for c in data["comparisons"]}
    assert rows[("Figure 15", "direction: stiffer support lowers the DTE")]["model"] == "lower"
    speed = float(rows[("Figure 6, t = 0.6 s", "input speed (rpm)")]["model"])
    assert abs(speed - 1520.0) < 15.0  # the D2 speed at the shift start (calibrated, docs/seed_001_fit.md)
    assert {"dte_support.png", "dte_tip_relief.png", "summary.html"} <= {p.name for p in (tmp_path / "p").iterdir()}
    assert data["not_reproduced"], "the page must say what it leaves out"


def _quick_page(seed: str, out: Path) -> dict:
    res = subprocess.run([sys.executable, "-m", "transmission_sim.cli", "paper", seed, "--out", str(out), "--quick"],
                         capture_output=True, text=True, cwd=ROOT, timeout=1200)
    assert res.returncode == 0, res.stderr
    data = json.loads((out / "comparisons.json").read_text())
    assert data["comparisons"] and data["not_reproduced"] and (out / "summary.html").is_file()
    assert {c["basis"] for c in data["comparisons"]} <= {"predicted", "calibrated", "chosen"}
    return {(c["item"], c["quantity"]): c for c in data["comparisons"]}


@pytest.mark.slow
def test_seed_003_page_quick_carries_the_hand_mesh_frequency(tmp_path):
    rows = _quick_page("003", tmp_path / "p")
    r_b = 0.075 * 0.9396926207859084  # cos 20 deg; 003 Table 1: two 2.8 kg discs of 75 mm pitch radius
    inertia = 2 * 0.5 * 2.8 * 0.075**2  # driver + gear 1 (i_L = 1: load = driver)
    f_n = (420e6 * (2 * r_b**2 / inertia)) ** 0.5 / (2 * 3.141592653589793)  # sqrt(k_0 / m_e) / 2 pi
    model = float(rows[("Table 1 (derived)", "linear mesh frequency f_n, NC, i_L = 1 (Hz)")]["model"])
    assert abs(model - f_n) < 0.5


@pytest.mark.slow
def test_seed_004_page_quick_carries_table3(tmp_path):
    rows = _quick_page("004", tmp_path / "p")
    for mode, hz in ((2, 959.0), (5, 7564.0)):  # 004 Table 3 as printed (calibrated: tools/fit_mt_rattle.py)
        model = float(rows[(f"Table 3, mode {mode}", "natural frequency (Hz), 3rd engaged, OD unloaded")]["model"])
        assert abs(model / hz - 1.0) < 0.01


@pytest.mark.slow
def test_seed_000_page_quick(tmp_path):
    rows = _quick_page("000", tmp_path / "p")
    assert any(item.startswith("Figure 21") for item, _ in rows)


@pytest.mark.slow
def test_seed_002_page_quick(tmp_path):
    rows = _quick_page("002", tmp_path / "p")
    table2 = next(c for (item, _), c in rows.items() if item.startswith("Table 2"))
    assert table2["basis"] == "calibrated"  # the bench follows 002's ramp by construction (scenario header)
