"""Value specifications: the lists are worked out by hand, bad specs name the argument."""

from __future__ import annotations

import pytest

from transmission_sim.sweep import SweepError, parse_values
from transmission_sim.sweep.values import spec_from_yaml


def test_list_of_numbers():
    spec = parse_values("1,2,3")
    assert spec.kind == "list"
    assert list(spec.values) == [1, 2, 3]


def test_list_reads_yaml_scalars():
    assert list(parse_values("1e-3, 2.5e-3").values) == [0.001, 0.0025]
    assert list(parse_values("exact,smoothed").values) == ["exact", "smoothed"]
    assert list(parse_values("7").values) == [7]


def test_linear_range_is_inclusive():
    spec = parse_values("0:1:5")
    assert spec.kind == "linear"
    assert list(spec.values) == [0.0, 0.25, 0.5, 0.75, 1.0]
    assert list(parse_values("2:2:1").values) == [2.0]
    assert list(parse_values("10:0:3").values) == [10.0, 5.0, 0.0]


def test_log_range_is_exact_decades():
    spec = parse_values("log:1e-3:1e-1:3")
    assert spec.kind == "log"
    assert list(spec.values) == [0.001, 0.01, 0.1]
    assert list(parse_values("log:1:1000:4").values) == [1.0, 10.0, 100.0, 1000.0]


@pytest.mark.parametrize("text, what", [
    ("", "empty"),
    ("1,,2", "empty item"),
    ("0:1", "start:stop:num"),
    ("0:1:2:3", "start:stop:num"),
    ("0:x:3", "'x'"),
    ("0:1:0", "num must be >= 1"),
    ("0:1:2.5", "'2.5'"),
    ("log:0:1:3", "> 0"),
    ("log:-1:1:3", "> 0"),
    ("log:1:10", "log:start:stop:num"),
    ("0:inf:3", "not finite"),
])
def test_bad_spec_names_the_argument(text, what):
    arg = f"--set engine.mean_torque_nm={text}"
    with pytest.raises(SweepError) as err:
        parse_values(text, arg)
    assert arg in str(err.value)
    assert what in str(err.value)


def test_sweep_error_is_a_value_error():
    # the command line turns ValueError into exit code 2
    assert issubclass(SweepError, ValueError)


def test_study_values_list_or_spec():
    assert list(spec_from_yaml([1e-5, 2e-5], "v").values) == [1e-5, 2e-5]
    assert list(spec_from_yaml("log:1e-5:1e-3:3", "v").values) == [1e-5, 1e-4, 1e-3]
    with pytest.raises(SweepError, match="study.yaml: parameters"):
        spec_from_yaml([], "study.yaml: parameters[0].values")
