"""tcu-import: a CSV in seed 000's form -> /tcu/command bag; replay gives the hand-computed commands.

The recording (logger units: ms, N m, mm, bar) has four rows at 0, 10, 20, 40 ms; the bag has one
command per 1 ms exchange step, 0..40 ms = 41 messages. Expected values are worked out by hand
from the rows below (ZOH: the last row at or before t; linear: the straight line between rows),
with the map's conversions: K1 + 2 N m (kiss-point offset), forks mm -> m, brake bar -> Pa.
"""

import math
import textwrap
from pathlib import Path

import pytest

from transmission_sim.bag import BagReader
from transmission_sim.bag.tcu_import import import_csv
from transmission_sim.bag.tcu_replay import TcuBagSchedule
from transmission_sim.cli import main

ROOT = Path(__file__).resolve().parents[2]

CSV = """\
# TCU variables as stored on the vehicle (seed 000 form)
time_ms,eng_trq_Nm,k1_trq_Nm,k2_trq_Nm,fork_13_mm,fork_24_mm,brake_bar
0,50,60,0,-8,0,0
10,70,40,10,-8,4,0.5
20,70,20,30,-8,8,1.0
40,60,0,50,0,8,1.0
"""

MAP = """\
time: {column: time_ms, unit: ms}
step_s: 1.0e-3
resample: RESAMPLE
fields:
  engine_torque_request_nm: {column: eng_trq_Nm, unit: N m}
  brake_pressure_pa: {column: brake_bar, unit: bar}
  throttle: {value: 0.2}
  clutch_capacity_nm:
    K1: {column: k1_trq_Nm, offset: 2.0}
    K2: {column: k2_trq_Nm}
  sleeve_position_m:
    fork_13: {column: fork_13_mm, unit: mm}
    fork_24: {column: fork_24_mm, unit: mm}
"""


def _files(tmp_path, csv=CSV, map_text=MAP, resample="zoh"):
    csv_path = tmp_path / "recording.csv"
    map_path = tmp_path / "map.yaml"
    csv_path.write_text(csv)
    map_path.write_text(map_text.replace("RESAMPLE", resample))
    return csv_path, map_path


def _command(schedule, t_ms):
    c = schedule.command_at(t_ms, t_ms * 1e-3)
    return {"eng": c.engine_torque_request_nm, "thr": c.throttle, "brake": c.brake_pressure_pa,
            "clutches": dict(zip(c.clutch_names, c.clutch_capacity_nm.tolist())),
            "sleeves": dict(zip(c.sleeve_names, c.sleeve_position_m.tolist()))}


def test_bag_has_one_command_per_step(tmp_path):
    csv_path, map_path = _files(tmp_path)
    summary = import_csv(csv_path, map_path, tmp_path / "bag")
    assert summary.messages == 41
    with BagReader(tmp_path / "bag") as r:
        assert r.topics() == {"/tcu/command": ("transmission_sim_msgs/msg/TcuCommand", 41)}
        msgs = [(t, m) for _, t, m in r.messages(["/tcu/command"])]
    assert [m.step for _, m in msgs] == list(range(41))
    assert all(t == k * 1_000_000 and m.header.stamp.sec * 10**9 + m.header.stamp.nanosec == t
               for k, (t, m) in enumerate(msgs))
    assert list(msgs[0][1].clutch_names) == ["K1", "K2"]
    assert list(msgs[0][1].sleeve_names) == ["fork_13", "fork_24"]


def test_zero_order_hold_replay_exact(tmp_path):
    csv_path, map_path = _files(tmp_path, resample="zoh")
    import_csv(csv_path, map_path, tmp_path / "bag")
    s = TcuBagSchedule(tmp_path / "bag")
    assert _command(s, 0) == {"eng": 50.0, "thr": 0.2, "brake": 0.0,
                              "clutches": {"K1": 62.0, "K2": 0.0}, "sleeves": {"fork_13": -0.008, "fork_24": 0.0}}
    assert _command(s, 9)["clutches"] == {"K1": 62.0, "K2": 0.0}          # still row 0 ms
    c10 = _command(s, 10)                                                   # exactly on row 10 ms
    assert (c10["eng"], c10["brake"], c10["clutches"], c10["sleeves"]) == (
        70.0, 50000.0, {"K1": 42.0, "K2": 10.0}, {"fork_13": -0.008, "fork_24": 0.004})
    c39 = _command(s, 39)                                                   # row 20 ms holds until 40
    assert (c39["eng"], c39["brake"], c39["clutches"]) == (70.0, 100000.0, {"K1": 22.0, "K2": 30.0})
    c40 = _command(s, 40)
    assert (c40["eng"], c40["clutches"], c40["sleeves"]) == (60.0, {"K1": 2.0, "K2": 50.0},
                                                               {"fork_13": 0.0, "fork_24": 0.008})
    assert _command(s, 100) == c40                                          # replay holds the last one


def test_linear_replay_interpolated(tmp_path):
    csv_path, map_path = _files(tmp_path, resample="linear")
    import_csv(csv_path, map_path, tmp_path / "bag")
    s = TcuBagSchedule(tmp_path / "bag")
    approx = lambda v: pytest.approx(v, rel=1e-12, abs=1e-15)  # noqa: E731
    c5 = _command(s, 5)    # halfway between rows 0 and 10 ms
    assert c5["eng"] == approx(60.0)                    # (50 + 70) / 2
    assert c5["brake"] == approx(25000.0)               # 0.25 bar
    assert c5["clutches"]["K1"] == approx(52.0)         # (60 + 40) / 2 + 2
    assert c5["clutches"]["K2"] == approx(5.0)
    assert c5["sleeves"]["fork_24"] == approx(0.002)    # 2 mm
    c30 = _command(s, 30)  # halfway between rows 20 and 40 ms
    assert c30["eng"] == approx(65.0)
    assert c30["clutches"] == {"K1": approx(12.0), "K2": approx(40.0)}
    assert c30["sleeves"] == {"fork_13": approx(-0.004), "fork_24": approx(0.008)}
    c23 = _command(s, 23)  # 3/20 of the way from 20 to 40 ms
    assert c23["clutches"]["K1"] == approx(20 - 20 * 3 / 20 + 2)   # 19.0
    assert c23["clutches"]["K2"] == approx(30 + 20 * 3 / 20)       # 33.0
    assert _command(s, 10)["clutches"] == {"K1": approx(42.0), "K2": approx(10.0)}  # rows exact


def test_delay_and_step_option(tmp_path):
    """seed 000's 0.2 s engine-torque delay as an import option, here 10 ms; a 5 ms step."""
    text = MAP.replace("unit: N m}", "unit: N m, delay_s: 0.01}")
    csv_path, map_path = _files(tmp_path, map_text=text, resample="zoh")
    summary = import_csv(csv_path, map_path, tmp_path / "bag", step_s=5e-3)
    assert summary.messages == 9  # 0, 5, ..., 40 ms
    s = TcuBagSchedule(tmp_path / "bag")
    assert [_command(s, t)["eng"] for t in (0, 5, 10, 15, 20, 25, 40)] == [50, 50, 50, 50, 70, 70, 70]
    assert _command(s, 15)["clutches"]["K1"] == 42.0  # undelayed column, row 10 ms


def test_cli_and_shipped_example(tmp_path, capsys):
    out = tmp_path / "example"
    rc = main(["tcu-import", str(ROOT / "config/tcu_maps/seed000_dct_upshift.csv"),
               "--map", str(ROOT / "config/tcu_maps/seed000_dct_upshift.yaml"), "--out", str(out)])
    assert rc == 0
    assert "801 messages" in capsys.readouterr().out
    s = TcuBagSchedule(out)
    c = _command(s, 410)  # torque phase, between the rows at 400 and 420 ms
    assert c["clutches"]["K1"] == pytest.approx((62.0 + 53.14) / 2 + 2.0)
    assert c["clutches"]["K2"] == pytest.approx((0.0 + 9.71) / 2 + 2.0)
    assert c["thr"] == pytest.approx(0.2) and c["sleeves"]["fork_24"] == pytest.approx(0.0081)


def test_replays_in_a_scenario(tmp_path):
    """The imported bag drives `tcu: {kind: bag}` of the DCT (its clutch and fork names): the offline
    run records the imported commands."""
    from transmission_sim.model import load_scenario
    from transmission_sim.simulate import simulate

    csv_path, map_path = _files(tmp_path, resample="linear")
    import_csv(csv_path, map_path, tmp_path / "tcu")
    overrides = {"run.duration_s": 0.01, "tcu.kind": "bag", "tcu.path": str(tmp_path / "tcu")}
    scenario = load_scenario(ROOT / "config/scenarios/dct_upshift_1_to_4.yaml", overrides=overrides)
    simulate(scenario, tmp_path / "run", overrides=overrides)
    with BagReader(tmp_path / "run") as r:
        recorded = [m for _, _, m in r.messages(["/tcu/command"])]
    assert [m.step for m in recorded] == list(range(10))
    assert [m.clutch_capacity_nm[0] for m in recorded] == pytest.approx([62.0 - 2.0 * k for k in range(10)])


# -- bad input: exit 2, one line naming the file and the row / column, nothing written --------

def _bad(tmp_path, capsys, csv=CSV, map_text=MAP):
    csv_path, map_path = _files(tmp_path, csv=csv, map_text=map_text)
    out = tmp_path / "bag"
    rc = main(["tcu-import", str(csv_path), "--map", str(map_path), "--out", str(out)])
    err = capsys.readouterr().err
    assert rc == 2
    assert not out.exists()
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    return lines[0]


def test_non_monotonic_time(tmp_path, capsys):
    line = _bad(tmp_path, capsys, csv=CSV.replace("40,60,0,50", "15,60,0,50"))
    assert "recording.csv" in line and "row 6" in line and "'time_ms'" in line  # file line 6


def test_nan_cell(tmp_path, capsys):
    line = _bad(tmp_path, capsys, csv=CSV.replace("10,70,40,10", "10,70,40,nan"))
    assert "recording.csv" in line and "row 4" in line and "'k2_trq_Nm'" in line and "NaN" in line


def test_empty_cell(tmp_path, capsys):
    line = _bad(tmp_path, capsys, csv=CSV.replace("20,70,20", "20,,20"))
    assert "recording.csv" in line and "row 5" in line and "'eng_trq_Nm'" in line and "empty" in line


def test_not_a_number(tmp_path, capsys):
    line = _bad(tmp_path, capsys, csv=CSV.replace("0,50,60,0,-8,0,0", "0,50,60,0,-8,0,x"))
    assert "recording.csv" in line and "row 3" in line and "'brake_bar'" in line


def test_unknown_column_in_csv(tmp_path, capsys):
    csv = CSV.replace("brake_bar\n", "brake_bar,oil_temp_C\n")
    csv = "\n".join(r + ",80" if r[:1].isdigit() else r for r in csv.splitlines()) + "\n"
    line = _bad(tmp_path, capsys, csv=csv)
    assert "recording.csv" in line and "column 'oil_temp_C'" in line and "not in the map" in line


def test_unknown_column_ignored_when_listed(tmp_path):
    csv = CSV.replace("brake_bar\n", "brake_bar,oil_temp_C\n")
    csv = "\n".join(r + "," if r[:1].isdigit() else r for r in csv.splitlines()) + "\n"  # empty: unused
    csv_path, map_path = _files(tmp_path, csv=csv, map_text=MAP + "ignore_columns: [oil_temp_C]\n")
    assert import_csv(csv_path, map_path, tmp_path / "bag").messages == 41


def test_map_names_a_column_missing_from_csv(tmp_path, capsys):
    line = _bad(tmp_path, capsys, map_text=MAP.replace("column: k2_trq_Nm", "column: k2_torque"))
    assert "recording.csv" in line and "column 'k2_torque'" in line and "missing" in line
    assert "fields.clutch_capacity_nm.K2" in line


def test_mapping_to_missing_field(tmp_path, capsys):
    line = _bad(tmp_path, capsys, map_text=MAP.replace("engine_torque_request_nm:", "engine_torque_nm:"))
    assert "map.yaml" in line and "fields.engine_torque_nm" in line and "no field" in line


def test_mapping_to_importer_field(tmp_path, capsys):
    line = _bad(tmp_path, capsys, map_text=MAP + "  step: {column: time_ms}\n")
    assert "map.yaml" in line and "fields.step" in line and "set by the importer" in line


def test_wrong_unit(tmp_path, capsys):
    line = _bad(tmp_path, capsys, map_text=MAP.replace("unit: bar", "unit: mm"))
    assert "map.yaml" in line and "fields.brake_pressure_pa.unit" in line and "pressure" in line


def test_throttle_out_of_range(tmp_path, capsys):
    line = _bad(tmp_path, capsys, map_text=MAP.replace("throttle: {value: 0.2}", "throttle: {column: k2_trq_Nm}"))
    assert "recording.csv" in line and "row 4" in line and "'k2_trq_Nm'" in line  # 10 > 1


def test_output_exists(tmp_path, capsys):
    csv_path, map_path = _files(tmp_path)
    (tmp_path / "bag").mkdir()
    rc = main(["tcu-import", str(csv_path), "--map", str(map_path), "--out", str(tmp_path / "bag")])
    assert rc == 2 and "exists" in capsys.readouterr().err


def test_constant_only_nan_engine_default(tmp_path):
    text = MAP.replace("  engine_torque_request_nm: {column: eng_trq_Nm, unit: N m}\n", "")
    csv_path, map_path = _files(tmp_path, map_text=text + "ignore_columns: [eng_trq_Nm]\n")
    import_csv(csv_path, map_path, tmp_path / "bag")
    assert math.isnan(_command(TcuBagSchedule(tmp_path / "bag"), 3)["eng"])  # "NaN when not used"


def test_module_docstring_example_map_loads(tmp_path):
    from transmission_sim.bag import tcu_import
    from transmission_sim.bag.tcu_import import load_map

    doc = tcu_import.__doc__
    block = doc[doc.index("    time: {column"):doc.index("Conversion:")]
    path = tmp_path / "doc_map.yaml"
    path.write_text(textwrap.dedent(block).split("\n\n")[0])
    m = load_map(path)
    assert set(m.clutches) == {"K1"} and m.scalars["throttle"].value == 0.2


# -- hostile recordings (issue 17, row 8): exit 2, one line naming the file, the row and the column --

def _import_cli(tmp_path, csv, capsys, *extra):
    csv_path, map_path = _files(tmp_path, csv=csv)
    code = main(["tcu-import", str(csv_path), "--map", str(map_path), "--out", str(tmp_path / "bag"), *extra])
    err = capsys.readouterr().err.strip()
    assert code == 2, err
    assert len(err.splitlines()) == 1, err
    assert not (tmp_path / "bag").exists()  # nothing half-written
    return err, csv_path


def test_a_last_time_that_would_overflow_int64_is_refused(tmp_path, capsys):
    err, csv_path = _import_cli(tmp_path, CSV.replace("\n40,60,", "\n1e15,60,"), capsys)
    assert str(csv_path) in err and "row 6" in err and "'time_ms'" in err and "more than the" in err


def test_a_first_time_far_before_the_rest_is_refused(tmp_path, capsys):
    err, csv_path = _import_cli(tmp_path, CSV.replace("\n0,50,", "\n-1e12,50,"), capsys)
    assert str(csv_path) in err and "'time_ms'" in err and "more than the" in err


def test_a_tiny_step_is_refused_naming_the_option(tmp_path, capsys):
    err, _ = _import_cli(tmp_path, CSV, capsys, "--step", "1e-9")
    assert err.startswith("transmission-sim: error: --step: ") and "more than the" in err


def test_a_value_that_overflows_in_the_unit_conversion_is_refused(tmp_path, capsys):
    big = CSV.replace("\n10,70,40,10,-8,4,0.5", "\n10,70,40,10,-8,4,1e308")  # bar -> Pa: 1e313 = inf
    err, csv_path = _import_cli(tmp_path, big, capsys)
    assert str(csv_path) in err and "row 4" in err and "'brake_bar'" in err and "not finite" in err
