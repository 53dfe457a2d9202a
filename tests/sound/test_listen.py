"""``listen``: band-limited resampling keeps the level, the WAV round trip keeps it within 0.1 dB
(issue 15), and bad input names what is wrong. References are signals built by hand."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from transmission_sim.sound import read_wav, resample, write_wav

ROOT = Path(__file__).resolve().parents[2]


def _db(a: float, b: float) -> float:
    return 20.0 * math.log10(a / b)


@pytest.mark.parametrize(("rate_in", "rate_out"), [(10_000.0, 48_000), (20_000.0, 44_100), (100_000.0, 48_000)])
def test_a_tone_keeps_its_level_and_frequency_through_the_resampling(rate_in, rate_out):
    f, amp = 1000.0, 250.0  # m/s^2
    t = np.arange(0.0, 0.5, 1.0 / rate_in)
    y = resample(amp * np.sin(2 * np.pi * f * t), rate_in, rate_out)
    assert y.size == pytest.approx(t.size * rate_out / rate_in, abs=2)
    core = y[rate_out // 20: -rate_out // 20]  # away from the filter's edge transients
    assert abs(_db(float(np.sqrt(np.mean(core**2))), amp / math.sqrt(2))) < 0.01
    spec = np.abs(np.fft.rfft(core * np.hanning(core.size)))
    assert np.fft.rfftfreq(core.size, 1.0 / rate_out)[np.argmax(spec)] == pytest.approx(f, abs=2.0)


def test_the_wav_round_trip_keeps_the_level_within_0p1_db(tmp_path):
    rng = np.random.default_rng(3)
    x = 40.0 * rng.standard_normal(48_000)  # m/s^2
    path = tmp_path / "a.wav"
    write_wav(path, x, 48_000, full_scale=500.0)
    rate, y = read_wav(path)
    assert rate == 48_000
    assert abs(_db(float(np.sqrt(np.mean((500.0 * y) ** 2))), float(np.sqrt(np.mean(x**2))))) < 0.1
    with pytest.raises(ValueError, match="would clip; give a full scale of at least"):
        write_wav(tmp_path / "b.wav", x, 48_000, full_scale=10.0)
    assert not (tmp_path / "b.wav").exists() and not list(tmp_path.glob(".b.wav*"))


@pytest.mark.slow
def test_listen_renders_a_bag_channel_with_its_level_and_refuses_an_unknown_one(tmp_path):
    from transmission_sim.analysis.clunk import housing_series_from_bag
    from transmission_sim.model import load_scenario
    from transmission_sim.simulate import simulate

    scenario = ROOT / "config" / "scenarios" / "mt_rattle_3rd_overdrive.yaml"
    bag = tmp_path / "bag"
    simulate(load_scenario(scenario, overrides={"run.duration_s": 0.3}), bag, overrides={"run.duration_s": 0.3})
    series = housing_series_from_bag(bag)
    channel = series.channel_names[0]
    x = series.acceleration_m_s2[:, 0]
    wav = tmp_path / "out.wav"
    res = subprocess.run([sys.executable, "-m", "transmission_sim.cli", "listen", str(bag), "--channel", channel,
                          "--out", str(wav)], capture_output=True, text=True, cwd=ROOT)
    assert res.returncode == 0, res.stderr
    cal = json.loads(wav.with_suffix(".json").read_text())
    rate, y = read_wav(wav)
    assert rate == 48_000 and cal["sample_rate_hz"] == 48_000 and cal["channel"] == channel
    assert y.size == pytest.approx(x.size * 48_000 * series.sample_period_s, abs=2)
    level = float(np.sqrt(np.mean((cal["full_scale_m_s2"] * y) ** 2)))
    assert abs(_db(level, float(np.sqrt(np.mean(x**2))))) < 0.1  # the same level in the WAV as in the bag
    bad = subprocess.run([sys.executable, "-m", "transmission_sim.cli", "listen", str(bag), "--channel", "nope",
                          "--out", str(tmp_path / "x.wav")], capture_output=True, text=True, cwd=ROOT)
    assert bad.returncode == 2 and "no channel 'nope'" in bad.stderr and channel in bad.stderr
    assert not (tmp_path / "x.wav").exists()
