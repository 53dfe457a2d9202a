"""The report's NVH quantities against hand-built signals: 1/3-octave band levels (IEC 61260-1
bands), engine-order cuts at constant speed and through a run-up, impact times (issue 15)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from transmission_sim.report.figures import impact_times
from transmission_sim.report.nvh import EngineTrack, order_cut_levels, third_octave_bands, third_octave_levels

FS = 20000.0


def _db(rms: float) -> float:
    return 20.0 * math.log10(rms / 1e-6)  # dB re 1e-6 m/s^2


def test_the_bands_are_the_base_10_third_octaves():
    fm, lo, hi = third_octave_bands(10000.0, 10.0)
    assert fm[list(np.round(fm)).index(1000.0)] == 1000.0  # the reference band, b = 0
    assert np.allclose(fm[1:] / fm[:-1], 10.0 ** 0.1)
    assert np.allclose(hi / lo, 10.0 ** 0.1) and np.allclose(np.sqrt(lo * hi), fm)
    assert lo[0] >= 10.0 and hi[-1] <= 10000.0


def test_a_tone_puts_its_rms_level_in_its_band():
    t = np.arange(int(4 * FS)) / FS
    amp = 3.0  # m/s^2
    fm, db = third_octave_levels(amp * np.sin(2 * math.pi * 1000.0 * t), FS)
    k = int(np.argmin(np.abs(fm - 1000.0)))
    assert db[k] == pytest.approx(_db(amp / math.sqrt(2.0)), abs=0.1)
    assert np.all(np.delete(db, [k - 1, k, k + 1]) < db[k] - 40.0)  # Hann leakage stays next door


def test_an_order_cut_gives_the_tone_level_at_constant_speed_and_through_a_run_up():
    t = np.arange(int(3 * FS)) / FS
    amp, order = 2.0, 4.0
    steady = EngineTrack("engine", t, np.full(t.size, 1500.0), (order,))
    x = amp * np.sin(2 * math.pi * order * 1500.0 / 60.0 * t)
    _, _, levels = order_cut_levels(x, FS, 0.0, steady)
    assert np.median(levels[0]) == pytest.approx(_db(amp / math.sqrt(2.0)), abs=0.1)
    rpm = 1000.0 + 1000.0 * t / t[-1]  # 1000 -> 2000 rpm in 3 s: the order sweeps 67 -> 133 Hz
    phase = 2 * math.pi * order / 60.0 * np.cumsum(rpm) / FS
    run_up = EngineTrack("engine", t, rpm, (order,))
    assert run_up.is_run_up and not steady.is_run_up
    _, speed, levels = order_cut_levels(amp * np.sin(phase), FS, 0.0, run_up)
    inner = (speed > 1100.0) & (speed < 1900.0)
    assert np.all(np.abs(levels[0][inner] - _db(amp / math.sqrt(2.0))) < 0.5)


def test_impact_times_are_the_entries_into_contact():
    t = np.arange(10) * 1e-3
    delta = np.array([0.0, 6.0, 6.0, 0.0, -6.0, -7.0, 0.0, 6.0, 0.0, 0.0]) * 1e-6  # x_b = 5 um
    drive, coast = impact_times(t, delta, 5e-6)
    assert list(drive) == pytest.approx([1e-3, 7e-3]) and list(coast) == pytest.approx([4e-3])
