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
    assert cal["unit"] == "m/s^2" and cal["quantity"] == f"housing acceleration {channel}"
    level = float(np.sqrt(np.mean((cal["full_scale"] * y) ** 2)))
    assert abs(_db(level, float(np.sqrt(np.mean(x**2))))) < 0.1  # the same level in the WAV as in the bag
    bad = subprocess.run([sys.executable, "-m", "transmission_sim.cli", "listen", str(bag), "--channel", "nope",
                          "--out", str(tmp_path / "x.wav")], capture_output=True, text=True, cwd=ROOT)
    assert bad.returncode == 2 and "no channel 'nope'" in bad.stderr and channel in bad.stderr
    assert not (tmp_path / "x.wav").exists()


@pytest.fixture(scope="module")
def dct_bag(tmp_path_factory):
    """0.4 s of the DCT upshift: the 2nd gear's engagement and its torque zero-crossings."""
    from transmission_sim.model import load_scenario
    from transmission_sim.simulate import simulate

    bag = tmp_path_factory.mktemp("dct") / "bag"
    overrides = {"run.duration_s": 0.4}
    simulate(load_scenario(ROOT / "config/scenarios/dct_upshift_1_to_4.yaml", overrides=overrides), bag,
             overrides=overrides)
    return bag


SOUND = ROOT / "config" / "sound" / "synthetic_sound_p1.csv"
GAIN_PA_PER_M_S2 = {"p1_x": 1.204 * 0.09 / (2 * math.pi), "p1_y": 1.204 * 0.12 / (2 * math.pi),
                    "p1_z": 1.204 * 0.12 / (2 * math.pi)}  # rho0 S / (2 pi r): tools/synthetic_sound_transfer.py


def _cli(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "transmission_sim.cli", *args], capture_output=True, text=True,
                          cwd=ROOT)


@pytest.mark.slow
def test_listen_renders_an_event_at_the_microphone_with_the_pistons_level(dct_bag, tmp_path):
    from transmission_sim.analysis.clunk import housing_series_from_bag
    from transmission_sim.sound.table import event_windows

    w = event_windows(dct_bag)[0]  # event 1
    wav = tmp_path / "event1.wav"
    res = _cli("listen", str(dct_bag), "--sound", str(SOUND), "--event", "1", "--out", str(wav))
    assert res.returncode == 0, res.stderr
    cal = json.loads(wav.with_suffix(".json").read_text())
    assert cal["unit"] == "Pa" and cal["quantity"] == "sound pressure mic_1m" and cal["event"].startswith("1: ")
    series = housing_series_from_bag(dct_bag)
    start, end = max(series.time_s[0], w.start_s - 0.25), min(series.time_s[-1], w.end_s + 0.25)
    assert (cal["start_s"], cal["end_s"]) == pytest.approx((start, end), abs=1e-3)
    rate, y = read_wav(wav)
    assert y.size == pytest.approx((cal["end_s"] - cal["start_s"]) * rate, abs=2)
    # the pressure of the synthetic set is the pistons' gains times the face accelerations (no delay)
    keep = (series.time_s >= cal["start_s"]) & (series.time_s < cal["end_s"])
    p = sum(g * series.acceleration_m_s2[keep, series.channel_names.index(c)] for c, g in GAIN_PA_PER_M_S2.items())
    p_all = sum(g * series.acceleration_m_s2[:, series.channel_names.index(c)] for c, g in GAIN_PA_PER_M_S2.items())
    p = p - float(np.mean(p_all))  # the transfer passes no DC
    assert abs(_db(float(np.sqrt(np.mean((cal["full_scale"] * y) ** 2))), float(np.sqrt(np.mean(p**2))))) < 0.1
    bad = _cli("listen", str(dct_bag), "--sound", str(SOUND), "--event", "999", "--out", str(tmp_path / "x.wav"))
    assert bad.returncode == 2 and "--event 999: the run has" in bad.stderr and not (tmp_path / "x.wav").exists()
    both = _cli("listen", str(dct_bag), "--channel", "p1_x", "--sound", str(SOUND), "--out", str(tmp_path / "y.wav"))
    assert both.returncode == 2 and "--mic" in both.stderr


@pytest.mark.slow
def test_indices_sound_gives_loudness_per_event_window_beside_the_clunk_rows(dct_bag):
    res = _cli("indices", str(dct_bag), "--clunk", "--sound", str(SOUND), "--json")
    assert res.returncode == 0, res.stderr
    doc = json.loads(res.stdout)
    sound, clunk = doc["sound"], doc["clunk"]
    assert sound["microphone"] == "mic_1m" and sound["synthetic"] is True
    windows = sorted({(r["start_s"], r["kind"]) for r in clunk["rows"]})  # one per window, several channels
    assert [r["kind"] for r in sound["rows"]] == [k for _, k in windows]
    assert [r["metrics"]["start_s"] for r in sound["rows"]] == pytest.approx([t for t, _ in windows], abs=1e-4)
    assert [r["number"] for r in sound["rows"]] == list(range(1, len(windows) + 1))
    for r in sound["rows"]:
        m = r["metrics"]
        assert m["loudness_max_sone"] >= m["loudness_n5_sone"] > 0.0 and m["sharpness_acum"] > 0.0
    # of two windows 10 dB or more apart in level, the louder has the higher stationary loudness
    rows = [r["metrics"] for r in sound["rows"]] + [sound["run"]]
    pairs = [(a, b) for a in rows for b in rows if a["spl_db"] >= b["spl_db"] + 10.0]
    assert pairs  # the 0.4 s holds windows 10 dB apart, so the check below judges something
    assert all(a["loudness_sone"] > b["loudness_sone"] for a, b in pairs)
