"""RK4 stability is checked before anything runs (issue 17, row 6): a substep that an element's own
rate makes unstable is refused, naming the element, by the Simulator, ``validate`` and
``simulate`` (exit 2, nothing written).

The numbers are worked out by hand: a viscous drag ``c`` on a body of inertia ``I`` decays at
rate ``c / I``; classical RK4 on y' = -lambda y diverges for lambda h > 2.785. The seed 004 model's
output body has I = 0.0006147 kg m^2 (config/models/mt_3rd_overdrive.yaml)."""

from __future__ import annotations

import subprocess
import sys
import warnings
from pathlib import Path

import pytest

from transmission_sim.model import ModelError, Simulator, compile_scenario, load_scenario

ROOT = Path(__file__).resolve().parents[2]
SCENARIO = ROOT / "config" / "scenarios" / "mt_rattle_3rd_overdrive.yaml"
I_OUTPUT = 0.0006147  # kg m^2
H = 1.0e-5  # s, the scenario's substep
DRAG = "model.couplings.drag_output.coefficient_nms_rad"


def _simulator(c: float) -> Simulator:
    scn = load_scenario(SCENARIO, overrides={DRAG: c})
    run = scn.run
    return Simulator(compile_scenario(scn), exchange_step_s=run.exchange_step_s, substep_s=run.substep_s,
                     output_rate_hz=run.output_rate_hz, engine_body=scn.engine.body)


def test_a_drag_beyond_the_rk4_limit_is_refused_naming_it_with_its_rate():
    c = 180.0  # c h / I = 2.93
    with pytest.raises(ModelError) as err:
        _simulator(c)
    assert err.value.key == "coupling 'drag_output'"
    rate = float(err.value.what.split("rate ")[1].split(" 1/s")[0])
    assert rate == pytest.approx(c / I_OUTPUT, rel=1e-3)  # printed to 4 digits
    assert "rate * substep = 2.93" in err.value.what


def test_just_below_the_limit_runs_with_a_warning_and_well_below_silently():
    c = 2.7 * I_OUTPUT / H  # c h / I = 2.7: stable, but near the limit
    with pytest.warns(RuntimeWarning, match="drag_output"):
        _simulator(c)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        _simulator(2.0 * I_OUTPUT / H)  # 2.0: no warning


def test_validate_and_simulate_refuse_it_with_exit_2_and_write_nothing(tmp_path):
    for cmd in (["validate"], ["simulate", "--out", str(tmp_path / "bag"), "--duration", "0.4"]):
        res = subprocess.run([sys.executable, "-m", "transmission_sim.cli", cmd[0], str(SCENARIO), *cmd[1:],
                              "--set", f"{DRAG}=180"], capture_output=True, text=True, cwd=ROOT, timeout=300)
        assert res.returncode == 2, res.stderr
        lines = res.stderr.strip().splitlines()
        assert len(lines) == 1 and "coupling 'drag_output'" in lines[0] and "RK4 stability limit" in lines[0]
    assert not (tmp_path / "bag").exists()
