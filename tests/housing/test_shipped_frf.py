"""The shipped FRF set: marked synthetic, the model's meshes, plausible modes and magnitudes."""

from __future__ import annotations

import numpy as np
import yaml

from transmission_sim.model.housing import HousingEstimator, load_frf_set

from .conftest import MESHES, REPO, SHIPPED_FRF


def test_marked_synthetic_and_wired_to_the_model() -> None:
    frf = load_frf_set(SHIPPED_FRF)
    assert frf.name.startswith("synthetic") and frf.is_synthetic
    assert "NOT MEASURED" in frf.description
    assert frf.inputs == MESHES
    assert frf.outputs == ("p1_x", "p1_y", "p1_z")
    modes = [m for row in frf.paths for p in row for m in p.modes]
    assert len(modes) >= 9
    assert all(1000.0 <= m.natural_frequency_hz <= 6000.0 for m in modes)
    assert all(0.02 <= m.damping_ratio <= 0.05 for m in modes)
    assert all(len(p.modes) >= 1 for row in frf.paths for p in row)


def test_accelerations_of_order_1_to_100_for_100_n() -> None:
    """100 N RMS broadband fluctuation on a 3000 N mean, on one mesh at a time, for 0.5 s."""
    frf = load_frf_set(SHIPPED_FRF)
    rng = np.random.default_rng(7)
    n = 10_000
    for j in range(3):
        forces = np.zeros((n, 3))
        forces[:, j] = 3000.0 + 100.0 * rng.standard_normal(n)
        est = HousingEstimator(frf, MESHES, 5e-5)
        y = np.concatenate([est.process(forces[k : k + 20]) for k in range(0, n, 20)])[2000:]
        rms = np.sqrt(np.mean(y**2, axis=0))
        assert np.all(rms > 1.0) and np.all(rms < 100.0), rms
        assert np.all(np.abs(y.mean(axis=0)) < 0.05 * rms)


def test_inputs_are_the_gear_meshes_of_the_model_file() -> None:
    """Guards against the FRF set and config/models/mt_3rd_overdrive.yaml drifting apart
    (read with plain YAML so the test does not need the model package)."""
    model = yaml.safe_load((REPO / "config" / "models" / "mt_3rd_overdrive.yaml").read_text(encoding="utf-8"))
    meshes = tuple(c["name"] for c in model["couplings"] if c["type"] == "gear_mesh")
    assert load_frf_set(SHIPPED_FRF).inputs == meshes == MESHES
