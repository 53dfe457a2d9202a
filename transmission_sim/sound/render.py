"""Render one housing-acceleration channel of a bag to a calibrated WAV file (issue 15).

- **Resampling** (:func:`resample`): from the bag's sample rate to the audio rate by polyphase
  filtering (``scipy.signal.resample_poly``, Kaiser-windowed FIR, beta 8.6): band-limited, so the
  content below both Nyquist frequencies keeps its level. The ratio is the exact fraction of the
  two rates when they are integers (10 kHz -> 48 kHz: 24/5).
- **Calibration**: the WAV holds 32-bit float samples ``x / full_scale``; full scale (1.0) is
  ``full_scale_m_s2`` (m/s^2), stated in the sidecar ``FILE.json`` (:class:`Calibration`). Reading back (:func:`read_wav` times full scale) gives the
  acceleration. A sample beyond full scale is refused (it would clip), naming the peak.
- Written to a temporary name and renamed: nothing half-written looks like a finished file.
"""

from __future__ import annotations

import json
import math
import os
from dataclasses import asdict, dataclass
from fractions import Fraction
from pathlib import Path

import numpy as np
import numpy.typing as npt
from scipy.io import wavfile
from scipy.signal import resample_poly

from transmission_sim.analysis.clunk import housing_series_from_bag
from transmission_sim.analysis.errors import AnalysisError

__all__ = ["AUDIO_RATES_HZ", "Calibration", "ListenResult", "listen", "read_wav", "resample", "write_wav"]

AUDIO_RATES_HZ = (44100, 48000)
"""Audio sample rates ``listen`` writes (Hz)."""


@dataclass(frozen=True)
class Calibration:
    """What a WAV file of ``listen`` means.

    Attributes:
        full_scale_m_s2: housing acceleration at digital full scale 1.0 (m/s^2).
        sample_rate_hz: the WAV's sample rate (Hz).
        source_rate_hz: the bag's sample rate of the channel (Hz).
        channel: the ``/housing/acceleration`` channel.
        bag: the bag read.
        start_s, end_s: the time window rendered (s, sim time).
        frf_set: the FRF set that produced the channel (the shipped ones are synthetic).
    """

    full_scale_m_s2: float
    sample_rate_hz: int
    source_rate_hz: float
    channel: str
    bag: str
    start_s: float
    end_s: float
    frf_set: str


@dataclass(frozen=True)
class ListenResult:
    wav: Path
    calibration_file: Path
    calibration: Calibration
    peak_m_s2: float
    rms_m_s2: float


def resample(x: npt.ArrayLike, rate_in_hz: float, rate_out_hz: float) -> np.ndarray:
    """``x`` sampled at ``rate_in_hz`` resampled to ``rate_out_hz`` (band-limited, polyphase)."""
    ratio = Fraction(rate_out_hz / rate_in_hz).limit_denominator(1000)
    if not math.isclose(float(ratio), rate_out_hz / rate_in_hz, rel_tol=1e-9):
        raise ValueError(f"no exact resampling ratio from {rate_in_hz:g} Hz to {rate_out_hz:g} Hz "
                         f"(nearest {ratio}); use a sample rate whose ratio to the audio rate is a fraction")
    return resample_poly(np.asarray(x, dtype=np.float64), ratio.numerator, ratio.denominator, window=("kaiser", 8.6))


def write_wav(path: Path, x: npt.ArrayLike, rate_hz: int, full_scale: float) -> None:
    """32-bit float mono WAV of ``x / full_scale`` at ``rate_hz``, written atomically."""
    y = np.asarray(x, dtype=np.float64) / full_scale
    peak = float(np.max(np.abs(y))) if y.size else 0.0
    if peak > 1.0:
        raise ValueError(f"{path}: the signal peaks at {peak:.3g} x full scale: it would clip; "
                         f"give a full scale of at least {peak * full_scale:.4g}")
    tmp = path.with_name(f".{path.name}.partial-{os.getpid()}")
    try:
        wavfile.write(tmp, rate_hz, y.astype(np.float32))
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)


def read_wav(path: Path | str) -> tuple[int, np.ndarray]:
    """(rate Hz, samples as float64 in units of full scale) of a WAV file."""
    rate, data = wavfile.read(path)
    if data.dtype.kind == "i":
        data = data / float(np.iinfo(data.dtype).max)
    return int(rate), np.asarray(data, dtype=np.float64)


def listen(bag: Path | str, channel: str, out: Path | str, rate_hz: int = 48000, full_scale_m_s2: float | None = None,
           window_s: tuple[float, float] | None = None) -> ListenResult:
    """Render channel ``channel`` of the bag's ``/housing/acceleration`` to the WAV file ``out``.

    Args:
        rate_hz: 44100 or 48000.
        full_scale_m_s2: acceleration at full scale; default the resampled channel's peak in the
            window, rounded up to 1, 2 or 5 times a power of ten.
        window_s: (start, end) sim time to render; default the whole run.

    Raises:
        AnalysisError: unreadable bag, unknown channel (naming the channels), empty window.
        ValueError: a bad rate or full scale, or a signal that would clip.
    """
    out = Path(out)
    if rate_hz not in AUDIO_RATES_HZ:
        raise ValueError(f"--rate {rate_hz}: expected one of {', '.join(map(str, AUDIO_RATES_HZ))} Hz")
    if out.exists():
        raise FileExistsError(f"{out}: output already exists; choose a new --out")
    series = housing_series_from_bag(bag)
    if channel not in series.channel_names:
        raise AnalysisError(f"{bag}: /housing/acceleration has no channel {channel!r} "
                            f"(channels: {', '.join(series.channel_names)})")
    t = series.time_s
    x = series.acceleration_m_s2[:, series.channel_names.index(channel)]
    start, end = window_s if window_s is not None else (float(t[0]), float(t[-1]) + series.sample_period_s)
    keep = (t >= start) & (t < end)
    if not keep.any():
        raise AnalysisError(f"{bag}: no /housing/acceleration sample in {start:g}..{end:g} s "
                            f"(the run covers {t[0]:g}..{t[-1]:g} s)")
    x = x[keep]
    source_rate = 1.0 / series.sample_period_s
    y = resample(x, source_rate, rate_hz)
    peak = float(np.max(np.abs(x)))
    if full_scale_m_s2 is None:  # the resampled peak: band-limited interpolation can overshoot the samples
        full_scale_m_s2 = _round_up(float(np.max(np.abs(y))))
    if not full_scale_m_s2 > 0.0:
        raise ValueError(f"--full-scale {full_scale_m_s2!r}: must be > 0 m/s^2")
    cal = Calibration(full_scale_m_s2, rate_hz, source_rate, channel, str(bag), start, end, series.frf_set)
    write_wav(out, y, rate_hz, full_scale_m_s2)
    side = out.with_suffix(".json")
    tmp = side.with_name(f".{side.name}.partial-{os.getpid()}")
    tmp.write_text(json.dumps(asdict(cal), indent=2) + "\n")
    os.replace(tmp, side)
    return ListenResult(out, side, cal, peak, float(np.sqrt(np.mean(x * x))))


def _round_up(peak: float) -> float:
    """1, 2 or 5 x 10^k at or above ``peak`` (a readable full scale); 1.0 for a silent channel."""
    if not peak > 0.0:
        return 1.0
    k = math.floor(math.log10(peak))
    for m in (1.0, 2.0, 5.0, 10.0):
        if m * 10.0**k >= peak:
            return m * 10.0**k
    return 10.0 ** (k + 1)  # pragma: no cover
