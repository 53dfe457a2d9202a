"""Shared helpers for the housing-estimator tests: in-memory FRF sets and band-limited forces."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np
import pytest

from transmission_sim.model.housing import FrfSet, frf_set_from_mapping

REPO = Path(__file__).resolve().parents[2]
SHIPPED_FRF = REPO / "config" / "frf" / "synthetic_mt_housing.yaml"
MESHES = ("headset", "gear_3rd", "gear_unloaded")  # mesh names of config/models/mt_3rd_overdrive.yaml


def mode(f_hz: float, zeta: float, a: float) -> dict[str, float]:
    return {"natural_frequency_hz": f_hz, "damping_ratio": zeta, "modal_constant_m_s2_n": a}


def frf_mapping(
    inputs: Sequence[str], outputs: Sequence[str], modes: dict[tuple[str, str], list[dict[str, float]]]
) -> dict[str, object]:
    """An FRF set mapping with the given modes per (input, output); other pairs get no modes."""
    return {
        "name": "synthetic_test",
        "description": "SYNTHETIC, NOT MEASURED: test set",
        "inputs": list(inputs),
        "outputs": list(outputs),
        "paths": [
            {"input": i, "output": o, "modes": modes.get((i, o), [])} for o in outputs for i in inputs
        ],
    }


def single_mode_set(f_hz: float, zeta: float, a: float, input_name: str = "headset") -> FrfSet:
    """One input, one output p1_x, one mode: a one-degree-of-freedom housing (A_r = 1/m)."""
    modes = {(input_name, "p1_x"): [mode(f_hz, zeta, a)]}
    return frf_set_from_mapping(frf_mapping([input_name], ["p1_x"], modes))


class Multisine:
    """A band-limited force history F(t) (N) that can be evaluated at any time.

    ``mean_n`` plus equal-amplitude random-phase sines every ``step_hz`` from ``step_hz`` up to
    ``f_max_hz`` (total RMS ``rms_n``), all multiplied by a raised-cosine ramp over ``ramp_s`` so
    the record starts from F = 0 without a step (a step is not band limited).
    """

    def __init__(
        self, seed: int, f_max_hz: float, rms_n: float = 100.0, mean_n: float = 2000.0,
        step_hz: float = 10.0, ramp_s: float = 0.01,
    ) -> None:
        rng = np.random.default_rng(seed)
        self.freq_hz = np.arange(step_hz, f_max_hz, step_hz)
        self.phase_rad = rng.uniform(0.0, 2.0 * np.pi, self.freq_hz.size)
        self.amp_n = rms_n * np.sqrt(2.0 / self.freq_hz.size)
        self.mean_n = mean_n
        self.ramp_s = ramp_s

    def __call__(self, t_s: np.ndarray) -> np.ndarray:
        t = np.asarray(t_s, dtype=float)
        out = np.full(t.shape, self.mean_n)
        for chunk in np.array_split(np.arange(self.freq_hz.size), max(1, self.freq_hz.size // 50)):
            arg = 2.0 * np.pi * self.freq_hz[chunk, None] * t[None, :] + self.phase_rad[chunk, None]
            out += self.amp_n * np.sin(arg).sum(axis=0)
        rising = 0.5 - 0.5 * np.cos(np.pi * np.clip(t, 0.0, self.ramp_s) / self.ramp_s)
        ramp = np.where(t < self.ramp_s, rising, 1.0)
        return ramp * out


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(12345)
