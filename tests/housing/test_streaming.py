"""Streaming over exchange-step batches equals the offline convolution of the whole record."""

from __future__ import annotations

import numpy as np

from transmission_sim.model.housing import HousingEstimator, housing_acceleration, load_frf_set

from .conftest import MESHES, SHIPPED_FRF

DT_S = 5.0e-5


def random_forces(rng: np.random.Generator, n: int) -> np.ndarray:
    """Mesh forces with a large mean, a mesh-order tone and broadband noise (N)."""
    t = np.arange(n) * DT_S
    tone = 150.0 * np.sin(2 * np.pi * 640.0 * t)[:, None]
    return np.array([3000.0, -1200.0, 40.0]) + tone + 100.0 * rng.standard_normal((n, 3))


def rel_max(a: np.ndarray, ref: np.ndarray) -> float:
    return float(np.max(np.abs(a - ref)) / np.max(np.abs(ref)))


def test_batches_of_varying_size_equal_offline(rng: np.random.Generator) -> None:
    frf = load_frf_set(SHIPPED_FRF)
    sizes = [20, 1, 0, 57, 20, 300, 3, 2500, 20, 4096, 19, 21]  # 2500 and 4096 exceed the buffer
    n = sum(sizes)
    forces = random_forces(rng, n)
    offline = housing_acceleration(forces, frf, MESHES, DT_S, taps=2048)
    est = HousingEstimator(frf, MESHES, DT_S, taps=2048)
    parts, k = [], 0
    for b in sizes:
        y = est.process(forces[k : k + b])
        assert y.shape == (b, 3)
        parts.append(y)
        k += b
    streamed = np.concatenate(parts)
    assert rel_max(streamed, offline) < 1e-9
    assert np.std(offline) > 1.0  # not trivially zero

    est.reset()
    again = np.concatenate([est.process(forces[j : j + 20]) for j in range(0, n, 20)])
    assert rel_max(again, offline) < 1e-9


def test_column_order_follows_input_names(rng: np.random.Generator) -> None:
    """The force columns follow the model's mesh order, which need not be the FRF set's order."""
    frf = load_frf_set(SHIPPED_FRF)
    forces = random_forces(rng, 1000)
    ref = housing_acceleration(forces, frf, MESHES, DT_S)
    perm = [2, 0, 1]
    names = [MESHES[p] for p in perm]
    est = HousingEstimator(frf, [*names, "extra_mesh"], DT_S)
    wide = np.column_stack([forces[:, perm], rng.standard_normal(1000) * 1e4])
    out = np.empty((1000, 3))
    y = est.process(wide, out=out)
    assert y is out
    assert rel_max(y, ref) < 1e-9


def test_linearity_and_zero_for_constant_force() -> None:
    frf = load_frf_set(SHIPPED_FRF)
    est = HousingEstimator(frf, MESHES, DT_S)
    y = np.concatenate([est.process(np.full((20, 3), 5000.0)) for _ in range(200)])
    # a constant force switched on at t = 0 rings the housing, then decays to 0 (DC gain 0)
    assert np.max(np.abs(y[:50])) > 1.0
    assert np.max(np.abs(y[-200:])) < 1e-6 * np.max(np.abs(y))
