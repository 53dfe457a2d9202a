"""The RK4 stability estimate sees drag elements (issue 20): a viscous drag of rate c/I far above
the RK4 limit (about 2.8/h for a decaying mode) is refused naming it (issue 17: it used to warn and
then blow up); the same model with a small drag does not warn."""

from __future__ import annotations

import warnings

import pytest

from transmission_sim.model import ModelError, Simulator, compile_model

from .helpers import model


def _sim(c_drag):
    m = model({"a": 0.01, "b": 0.02}, [
        {"type": "shaft", "name": "s", "body_a": "a", "body_b": "b", "stiffness_nm_rad": 10.0},
        {"type": "drag", "name": "d", "body": "b", "coefficient_nms_rad": c_drag},
    ])  # fmt: skip
    return Simulator(compile_model(m), exchange_step_s=1e-3, substep_s=1e-4, output_rate_hz=1e3, engine_body="a")


def test_stiff_drag_is_refused():
    # rate c/I = 20 / 0.02 = 1000 1/s, times h = 1e-4 s is 0.1: fine; 2e3 N m s/rad -> 10: unstable
    with pytest.raises(ModelError, match=r"coupling 'd'.*rate 1e\+05 1/s.*rate \* substep = 10 > 2\.78"):
        _sim(2.0e3)


def test_small_drag_does_not_warn():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        _sim(20.0)
