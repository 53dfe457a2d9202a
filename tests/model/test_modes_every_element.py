"""``modes`` linearises every element that carries stiffness (issue 20): a dual-mass flywheel (an
``nl`` element) against the hand-computed two-inertia frequency, and on every shipped scenario
the rigid-mode count equals the number of free subsystems under the initial lock state, counted
here from the kinematic constraints the YAML states, not from the modal code."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from transmission_sim.model import load_scenario, modal_analysis

from .helpers import model

ROOT = Path(__file__).resolve().parents[2]
SCENARIOS = sorted((ROOT / "config" / "scenarios").glob("*.yaml"))


def test_dual_mass_flywheel_two_inertias_frequency_by_hand():
    j1, j2, k1, k2 = 0.12, 0.05, 300.0, 900.0
    m = model({"primary": j1, "secondary": j2}, [{
        "type": "dual_mass_flywheel", "name": "dmf", "body_a": "primary", "body_b": "secondary",
        "stage1_stiffness_nm_rad": k1, "stage2_stiffness_nm_rad": k2, "stage2_angle_rad": 0.5,
        "free_play_half_angle_rad": 0.02, "friction_torque_nm": 5.0,
    }])  # fmt: skip
    modes = modal_analysis(m)
    assert modes.rigid_mode_count == 1
    f_hand = math.sqrt(k1 * (1 / j1 + 1 / j2)) / (2 * math.pi)  # stage 1, free play closed
    assert modes.frequencies_hz.shape == (1,)
    assert modes.frequencies_hz[0] == pytest.approx(f_hand, rel=1e-6)


def _free_subsystems(scenario_path: Path) -> tuple[int, int]:
    """(coordinates left by the locked clutches, rigid degrees of freedom) from the model: n - rank
    of the speed constraints of every element that ties its bodies at the start (stiffness or lock)."""
    scn = load_scenario(scenario_path)
    names = list(scn.model.body_names)  # as resolved: a scenario's overrides may add bodies (model.bodies+)
    idx = {n: i for i, n in enumerate(names)}
    rows = []
    locks = []

    def tie(*pairs, lock=False):
        g = np.zeros(len(names))
        for body, coef in pairs:
            if body != "ground":
                g[idx[body]] += coef
        rows.append(g)
        if lock:
            locks.append(g)

    for c in scn.model.couplings:
        t = type(c).TYPE
        if t in ("shaft", "clutch_damper", "torsional_backlash", "dual_mass_flywheel"):
            tie((c.body_a, 1.0), (c.body_b, -1.0))
        elif t == "gear_mesh":  # delta = r_a th_a - r_b th_b (- x of a support body)
            tie((c.body_a, c.base_radius_a_m), (c.body_b, -c.base_radius_b_m),
                *(((c.support_body, -1.0),) if c.support_body else ()))
        elif t == "mesh_support":  # the support body's spring to the housing
            tie((c.body, 1.0))
        elif t == "planetary_set":
            for _, a, b, cc, ca, cb, ccc in c.mesh_coefficients():
                tie((a, ca), (b, cb), (cc, ccc))
        elif t == "friction_clutch" and c.initial_capacity_nm > 0.0:
            tie((c.body_a, 1.0), (c.body_b, -1.0), lock=True)
        elif t == "synchronizer" and c.side * c.initial_position_m >= c.dog_position_m:
            tie((c.gear, 1.0), (c.shaft, -1.0))
    rank = np.linalg.matrix_rank(np.array(rows)) if rows else 0
    n_coords = len(names) - (np.linalg.matrix_rank(np.array(locks)) if locks else 0)
    return n_coords, len(names) - rank


@pytest.mark.parametrize("path", SCENARIOS, ids=[p.stem for p in SCENARIOS])
def test_rigid_modes_equal_free_subsystems_of_every_shipped_scenario(path):
    n, free = _free_subsystems(path)
    modes = modal_analysis(load_scenario(path).model)
    assert modes.rigid_mode_count == free
    assert modes.frequencies_hz.shape == (n - free,)
    assert np.all(modes.frequencies_hz > 0.0)
