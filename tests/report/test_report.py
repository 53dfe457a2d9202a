"""``report`` on a bag of a short offline run: every expected figure, at the fixed size; the summary.

The expected figure set is derived from the model and FRF files (meshes = couplings of type
gear_mesh, housing channels = FRF outputs), not from the report code.
"""

from __future__ import annotations

import dataclasses
import json
import struct
from pathlib import Path

import numpy as np
import pytest
import yaml

from transmission_sim.analysis import IndexTable, MeshIndices, indices_from_bag
from transmission_sim.model import load_scenario
from transmission_sim.report import FIGURE_PIXELS, ReportError, make_report
from transmission_sim.report.data import TcuSeries, event_windows_from_tcu, read_run
from transmission_sim.report.figures import envelope, speeds
from transmission_sim.simulate import simulate

ROOT = Path(__file__).resolve().parents[2]
SCENARIO = ROOT / "config" / "scenarios" / "mt_rattle_3rd_overdrive.yaml"
MODEL = ROOT / "config" / "models" / "mt_3rd_overdrive.yaml"
FRF = ROOT / "config" / "frf" / "synthetic_mt_housing.yaml"
OVERRIDES = {"run.duration_s": 0.3, "indices.skip_s": 0.1}


def _meshes() -> list[str]:
    return [c["name"] for c in yaml.safe_load(MODEL.read_text())["couplings"] if c["type"] == "gear_mesh"]


def _channels() -> list[str]:
    return list(yaml.safe_load(FRF.read_text())["outputs"])


def _png_size(path: Path) -> tuple[int, int]:
    head = path.read_bytes()[:24]
    assert head[:8] == b"\x89PNG\r\n\x1a\n", path
    return struct.unpack(">II", head[16:24])


@pytest.fixture(scope="module")
def bag(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("run") / "bag"
    simulate(load_scenario(SCENARIO, overrides=OVERRIDES), path, overrides=OVERRIDES)
    return path


@pytest.fixture(scope="module")
def report(bag, tmp_path_factory):
    return make_report(bag, tmp_path_factory.mktemp("rep") / "report")


def _has_orders() -> bool:
    """The scenario's engine has firing orders (harmonics), so the report marks and cuts them."""
    return bool(yaml.safe_load(SCENARIO.read_text())["engine"].get("harmonics"))


def test_every_expected_figure_at_the_fixed_size(report):
    expected = {"speeds.png", "coupling_torques.png", "housing_acceleration.png", "housing_psd.png",
                "housing_third_octave.png", "rattle_index.png"}
    for m in _meshes():  # the engine body is in the bag: a Campbell diagram per mesh and channel
        expected |= {f"mesh_{m}_force.png", f"mesh_{m}_displacement.png", f"mesh_{m}_acceleration.png",
                     f"mesh_{m}_campbell.png"}
    expected |= {f"housing_campbell_{c}.png" for c in _channels()}
    assert _has_orders()
    expected |= {"housing_order_cuts.png", "mesh_order_cuts.png"}
    written = {p.name for p in report.out.glob("*.png")}
    assert written == expected
    assert FIGURE_PIXELS == (1000, 400)
    for name in expected:
        path = report.out / name
        assert path.stat().st_size > 5000, name   # a real plot, not an empty canvas
        assert _png_size(path) == (1000, 400), name


def test_summary_lists_every_index_and_mesh(report):
    # displacements are shown in um, under their field name without the unit suffix _m
    index_names = [_page_name(f.name) for f in dataclasses.fields(MeshIndices) if f.name != "name"]
    overall = ["overall_rattle_index", "total_power_loss_w", "skip_s", "analysed_s"]
    assert set(overall) <= {f.name for f in dataclasses.fields(IndexTable)}
    for page in ("summary.md", "summary.html"):
        text = (report.out / page).read_text()
        for name in index_names + overall:
            assert name in text, (page, name)
        for mesh in _meshes():
            assert mesh in text, (page, mesh)
        for png in report.out.glob("*.png"):
            assert png.name in text, (page, png.name)


def _page_name(field: str) -> str:
    return field[:-2] if field.endswith("_m") else field


def test_summary_shows_displacements_in_micrometres(report):
    md = (report.out / "summary.md").read_text()
    header = next(line for line in md.splitlines() if line.startswith("| index | unit | meaning |"))
    meshes = [c.strip() for c in header.strip("|").split("|")[3:]]
    row = next(line for line in md.splitlines() if line.startswith("| `half_backlash` | um"))
    cells = [float(c.strip()) for c in row.strip("|").split("|")[3:]]
    # the model file states the backlash in metres; the page shows it in um
    stated = {c["name"]: c["half_backlash_m"] for c in yaml.safe_load(MODEL.read_text())["couplings"]
              if c["type"] == "gear_mesh"}
    assert cells == pytest.approx([stated[m] * 1e6 for m in meshes], rel=1e-9)


def test_summary_numbers_are_the_bag_indices(bag, report):
    table = indices_from_bag(bag)
    assert table.skip_s == pytest.approx(0.1)
    assert json.loads((report.out / "indices.json").read_text()) == table.to_dict()
    md = (report.out / "summary.md").read_text()
    row = next(line for line in md.splitlines() if line.startswith("| `rattle_index_w`"))
    cells = [c.strip() for c in row.strip("|").split("|")][3:]
    assert [float(c) for c in cells] == pytest.approx([m.rattle_index_w for m in table.meshes], rel=1e-4)


def test_existing_output_is_refused(bag, tmp_path):
    out = tmp_path / "report"
    out.mkdir()
    with pytest.raises(ReportError, match="already exists"):
        make_report(bag, out)
    assert list(out.iterdir()) == []
    assert issubclass(ReportError, ValueError)   # exit code 2 on the command line


def test_bad_bag_writes_nothing(tmp_path):
    with pytest.raises(ReportError, match="no_bag"):
        make_report(tmp_path / "no_bag", tmp_path / "report")
    assert not (tmp_path / "report").exists()


def test_event_windows_from_tcu_changes():
    # 1 ms steps; sleeve moves during steps 100..110 (0.100-0.110 s), clutch steps at 0.500 s
    n = 1000
    t = np.arange(n) * 1e-3
    sleeve = np.zeros((n, 1))
    sleeve[100:111, 0] = np.linspace(0.0, 0.01, 11)
    sleeve[111:, 0] = 0.01
    clutch = np.full((n, 1), 300.0)
    clutch[500:, 0] = 0.0
    tcu = TcuSeries(time_s=t, step_s=1e-3, clutch_names=("c1",), clutch_capacity_nm=clutch,
                    sleeve_names=("s12",), sleeve_position_m=sleeve)
    windows = event_windows_from_tcu(tcu)
    assert [(w.name, round(w.start_s, 6), round(w.end_s, 6)) for w in windows] == [
        ("s12", 0.101, 0.111), ("c1", 0.5, 0.501)]
    still = TcuSeries(time_s=t, step_s=1e-3, clutch_names=(), clutch_capacity_nm=np.zeros((n, 0)),
                      sleeve_names=(), sleeve_position_m=np.zeros((n, 0)))
    assert event_windows_from_tcu(still) == ()


def test_figures_draw_event_windows(bag):
    from transmission_sim.report.data import EventWindow

    run = dataclasses.replace(read_run(bag), events=(EventWindow("1-2 upshift", 0.12, 0.18),))
    fig = speeds(run)
    ax = fig.axes[0]
    assert any(t.get_text() == "1-2 upshift" for t in ax.texts)


def test_envelope_keeps_extremes():
    t = np.arange(100_000) * 1e-5
    y = np.zeros_like(t)
    y[12345] = 7.0
    y[67890] = -3.0
    te, ye = envelope(t, y, max_points=500)
    assert ye.size <= 1002
    assert ye.max() == 7.0 and ye.min() == -3.0
    small_t, small_y = envelope(t[:800], y[:800], max_points=500)
    assert small_y.size == 800


SHIPPED = {  # one scenario per seed system, a short stretch of each
    "dct_upshift_1_to_4": 0.2, "dct_rattle_1st": 0.1, "gear_pair_ci": 0.01, "at8_d2_to_d3": 0.1,
}  # fmt: skip


@pytest.mark.parametrize(("name", "duration_s"), SHIPPED.items(), ids=list(SHIPPED))
def test_report_of_each_seed_scenario(name, duration_s, tmp_path):
    overrides = {"run.duration_s": duration_s, "indices.skip_s": 0.0}
    scenario = load_scenario(ROOT / "config" / "scenarios" / f"{name}.yaml", overrides=overrides)
    simulate(scenario, tmp_path / "bag", overrides=overrides)
    rep = make_report(tmp_path / "bag", tmp_path / "report")
    pngs = sorted(rep.out.glob("*.png"))
    meshes = [m.name for m in indices_from_bag(tmp_path / "bag").meshes]
    assert meshes  # every seed system has gear meshes
    assert {"speeds.png", "coupling_torques.png", "rattle_index.png"} <= {p.name for p in pngs}
    for png in pngs:
        assert png.stat().st_size > 5000, png.name
        assert _png_size(png) == FIGURE_PIXELS, png.name
    index_names = [_page_name(f.name) for f in dataclasses.fields(MeshIndices) if f.name != "name"]
    text = (rep.out / "summary.md").read_text()
    for item in index_names + [p.name for p in pngs] + meshes:
        assert item in text, item


@pytest.mark.slow
def test_a_shift_report_has_the_event_tables_and_plays_each_event(tmp_path):
    from transmission_sim.analysis.clunk import clunk_from_bag
    from transmission_sim.analysis.shift_events import shift_events_from_bag
    from transmission_sim.sound import read_wav

    overrides = {"run.duration_s": 0.4}
    scenario = ROOT / "config" / "scenarios" / "dct_upshift_1_to_4.yaml"
    simulate(load_scenario(scenario, overrides=overrides), tmp_path / "bag", overrides=overrides)
    sound = ROOT / "config" / "sound" / "synthetic_sound_p1.csv"
    rep = make_report(tmp_path / "bag", tmp_path / "report", sound_transfer=sound)
    page = (rep.out / "summary.html").read_text()
    events = shift_events_from_bag(tmp_path / "bag")
    clunk = [r for r in clunk_from_bag(tmp_path / "bag").rows if r.channel.endswith("_mag")]
    assert events and clunk
    for title in ("Shift events", "Clunk per event window", "Sound at the microphone"):
        assert f"<h2>{title}</h2>" in page
    for e in events:
        assert f"<td>{e.kind.value}</td>" in page
    windows = sorted({(r.start_s, r.kind) for r in clunk})
    wavs = sorted(rep.out.glob("sound_event_*.wav"))
    assert len(wavs) == len(windows) and (rep.out / "sound_run.wav").exists()
    assert page.count("<audio controls") == len(windows) + 1
    for wav in wavs:
        cal = json.loads(wav.with_suffix(".json").read_text())
        rate, y = read_wav(wav)
        assert cal["unit"] == "Pa" and rate == 48000 and 0.0 < float(np.max(np.abs(y))) <= 1.0
        assert y.size == pytest.approx((cal["end_s"] - cal["start_s"]) * rate, abs=2)
