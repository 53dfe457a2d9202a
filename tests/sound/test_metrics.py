"""Psychoacoustic metrics and the sound transfer against the standards' own reference cases and
hand-built signals (issue 15).

- ISO 532-1 defines the sone: a 1 kHz tone at 40 dB SPL (frontal free field) is 1 sone, and
  loudness doubles for every 10 phon above 40 (1 kHz at 50 dB = 2 sone). ISO 532-1:2017 Annex B
  lets an implementation deviate by up to 5 % from the reference values: the tolerance here.
- DIN 45692 defines the acum: a critical-band-wide noise centred on 1 kHz at 60 dB is 1 acum;
  its reference table allows 0.05 acum.
- The synthetic sound transfer is rho0 S / (2 pi r) per face (tools/synthetic_sound_transfer.py,
  Kinsler eq. 7.4.17 at ka -> 0): a tone through it keeps its shape, times that gain.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from transmission_sim.analysis.clunk import HousingSeries
from transmission_sim.analysis.errors import AnalysisError
from transmission_sim.sound.metrics import P_REF_PA, loudness_series, sound_metrics, spl_db, window_metrics
from transmission_sim.sound.transfer import load_sound_transfer, pressure_at

ROOT = Path(__file__).resolve().parents[2]
FS = 48000
ISO_532_1_TOLERANCE = 0.05  # relative
DIN_45692_TOLERANCE_ACUM = 0.05


def _tone(level_db: float, f_hz: float = 1000.0, seconds: float = 1.0) -> np.ndarray:
    t = np.arange(int(seconds * FS)) / FS
    return math.sqrt(2.0) * P_REF_PA * 10.0 ** (level_db / 20.0) * np.sin(2.0 * math.pi * f_hz * t)


def _band_noise(level_db: float, low_hz: float, high_hz: float, seconds: float = 2.0) -> np.ndarray:
    n = int(seconds * FS)
    spec = np.fft.rfft(np.random.default_rng(7).standard_normal(n))
    f = np.fft.rfftfreq(n, 1.0 / FS)
    spec[(f < low_hz) | (f > high_hz)] = 0.0
    x = np.fft.irfft(spec, n)
    return x * P_REF_PA * 10.0 ** (level_db / 20.0) / np.sqrt(np.mean(x * x))


def test_a_1_khz_tone_at_40_db_is_1_sone_and_at_50_db_2_sone():
    for level, sone in ((40.0, 1.0), (50.0, 2.0)):
        m = sound_metrics(_tone(level), FS)
        assert m.spl_db == pytest.approx(level, abs=0.01)
        assert m.loudness_sone == pytest.approx(sone, rel=ISO_532_1_TOLERANCE)
        # a steady tone: the time-varying loudness settles on the stationary value
        assert m.loudness_n5_sone == pytest.approx(sone, rel=ISO_532_1_TOLERANCE)


def test_a_critical_band_noise_at_1_khz_and_60_db_is_1_acum():
    m = sound_metrics(_band_noise(60.0, 920.0, 1080.0), FS)  # the critical band at 1 kHz: 160 Hz wide
    assert m.spl_db == pytest.approx(60.0, abs=0.01)
    assert m.sharpness_acum == pytest.approx(1.0, abs=DIN_45692_TOLERANCE_ACUM)


def test_high_frequency_noise_is_sharper_than_low_and_a_louder_one_louder():
    low = sound_metrics(_band_noise(60.0, 200.0, 400.0), FS)
    high = sound_metrics(_band_noise(60.0, 4000.0, 8000.0), FS)
    loud = sound_metrics(_band_noise(70.0, 200.0, 400.0), FS)
    assert high.sharpness_acum > 2.0 * low.sharpness_acum
    assert loud.loudness_sone > 1.6 * low.loudness_sone  # +10 dB: about twice as loud


def test_a_tone_burst_window_finds_the_burst_loudness_from_the_whole_record():
    quiet = np.zeros(FS)
    burst = _tone(60.0, seconds=0.3)
    p = np.concatenate([quiet, burst, quiet])
    t0 = 10.0  # sim time of the first sample
    whole = loudness_series(p, FS, t0)
    steady = sound_metrics(_tone(60.0), FS).loudness_sone
    m = window_metrics(p, FS, t0 + 1.0, t0 + 1.3, t0_s=t0, loudness=whole)
    assert m.start_s == pytest.approx(11.0) and m.end_s == pytest.approx(11.3)
    assert m.loudness_max_sone == pytest.approx(steady, rel=0.1)
    silent = window_metrics(p, FS, t0 + 0.2, t0 + 0.6, t0_s=t0, loudness=whole)
    assert silent.loudness_max_sone < 0.01 * steady and silent.spl_db == -math.inf


def test_metrics_refuse_a_wrong_rate_or_a_too_short_window():
    with pytest.raises(ValueError, match="48000"):
        sound_metrics(_tone(40.0)[:24000], 24000)
    with pytest.raises(ValueError, match="10 ms"):
        sound_metrics(_tone(40.0)[:100], FS)


def test_spl_of_a_tone_is_its_rms_level():
    assert spl_db(_tone(94.0)) == pytest.approx(94.0, abs=1e-6)  # 1 Pa RMS = 93.98 dB


def _series(acc: np.ndarray, names: tuple[str, ...], rate_hz: float) -> HousingSeries:
    return HousingSeries(np.arange(acc.shape[0]) / rate_hz, names, acc, "synthetic_test", 1.0 / rate_hz)


def test_the_synthetic_transfer_is_a_baffled_piston_gain_per_face():
    rate = 20000.0
    t = np.arange(int(rate)) / rate
    amp = np.array([10.0, 20.0, -5.0])  # m/s^2 on x, y, z
    acc = np.sin(2.0 * math.pi * 700.0 * t)[:, None] * amp[None, :]
    p = pressure_at(_series(acc, ("p1_x", "p1_y", "p1_z"), rate),
                    load_sound_transfer(ROOT / "config/sound/synthetic_sound_p1.csv"))
    area = np.array([0.09, 0.12, 0.12])  # m^2 (tools/synthetic_sound_transfer.py)
    gain = float(np.sum(1.204 * area * amp) / (2.0 * math.pi * 1.0))  # rho0 S a / (2 pi r), r = 1 m
    assert p.rate_hz == FS and p.microphone == "mic_1m" and p.channels == ("p1_x", "p1_y", "p1_z")
    core = p.pressure_pa[FS // 10: -FS // 10]
    tt = np.arange(p.pressure_pa.size)[FS // 10: -FS // 10] / FS
    expected = gain * np.sin(2.0 * math.pi * 700.0 * tt)
    assert np.max(np.abs(core - expected)) < 1e-3 * abs(gain)


def test_a_transfer_names_the_channel_or_microphone_it_misses():
    transfer = load_sound_transfer(ROOT / "config/sound/synthetic_sound_p1.csv")
    series = _series(np.zeros((2000, 1)), ("p1_r",), 20000.0)
    with pytest.raises(AnalysisError, match=r"p1_x, p1_y, p1_z not in /housing/acceleration \(channels: p1_r\)"):
        pressure_at(series, transfer)
    with pytest.raises(AnalysisError, match=r"no microphone 'mic_2' \(outputs: mic_1m\)"):
        pressure_at(_series(np.zeros((2000, 3)), ("p1_x", "p1_y", "p1_z"), 20000.0), transfer, "mic_2")
