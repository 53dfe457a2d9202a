"""Render one housing-acceleration channel of a bag, or the sound pressure at a microphone, to a
calibrated WAV file (issue 15).

- **What**: a ``/housing/acceleration`` channel (m/s^2), or, with a sound-transfer set, the pressure
  at one of its microphones (Pa, :func:`transmission_sim.sound.transfer.pressure_at`, computed over
  the whole record and then cut to the window).
- **When**: the whole run, a ``window_s``, or event window N of the clunk table (``event``, 1-based
  as ``indices --sound`` numbers them) with :data:`EVENT_CONTEXT_S` before and after it, so the
  event is heard in its context.

- **Resampling** (:func:`resample`): from the bag's sample rate to the audio rate by polyphase
  filtering (``scipy.signal.resample_poly``, Kaiser-windowed FIR, beta 8.6): band-limited, so the
  content below both Nyquist frequencies keeps its level. The ratio is the exact fraction of the
  two rates when they are integers (10 kHz -> 48 kHz: 24/5).
- **Calibration**: the WAV holds 32-bit float samples ``x / full_scale``; full scale (1.0) is
  ``full_scale`` in ``unit`` (m/s^2 or Pa), stated in the sidecar ``FILE.json``
  (:class:`Calibration`). Reading back (:func:`read_wav` times full scale) gives the signal. A sample beyond full scale is refused (it would clip), naming the peak.
- Written to a temporary name and renamed: nothing half-written looks like a finished file.
"""

from __future__ import annotations

import json
import math
import os
from dataclasses import asdict, dataclass
from fractions import Fraction
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt
from scipy.io import wavfile
from scipy.signal import resample_poly

from transmission_sim.analysis.clunk import HousingSeries, housing_series_from_bag
from transmission_sim.analysis.errors import AnalysisError

__all__ = ["AUDIO_RATES_HZ", "EVENT_CONTEXT_S", "Calibration", "ListenResult", "listen", "read_wav", "resample",
           "write_calibrated", "write_wav"]

AUDIO_RATES_HZ = (44100, 48000)
"""Audio sample rates ``listen`` writes (Hz)."""
EVENT_CONTEXT_S = 0.25
"""Sound rendered before and after an event window (s)."""


@dataclass(frozen=True)
class Calibration:
    """What a WAV file of ``listen`` means.

    Attributes:
        full_scale: the signal at digital full scale 1.0, in ``unit``.
        unit: ``m/s^2`` (a housing channel) or ``Pa`` (a microphone).
        quantity: ``housing acceleration <channel>`` or ``sound pressure <microphone>``.
        sample_rate_hz: the WAV's sample rate (Hz).
        source_rate_hz: the bag's sample rate of the housing channels (Hz).
        channel: the ``/housing/acceleration`` channel, or the microphone.
        bag: the bag read.
        start_s, end_s: the time window rendered (s, sim time).
        frf_set: the FRF set that produced the accelerations (the shipped ones are synthetic).
        sound_transfer: the sound-transfer set and its file, ``""`` for an acceleration.
        event: the event window rendered (``"N: kind element start..end"``), ``""`` if none.
    """

    full_scale: float
    unit: str
    quantity: str
    sample_rate_hz: int
    source_rate_hz: float
    channel: str
    bag: str
    start_s: float
    end_s: float
    frf_set: str
    sound_transfer: str = ""
    event: str = ""


@dataclass(frozen=True)
class ListenResult:
    wav: Path
    calibration_file: Path
    calibration: Calibration
    peak: float
    rms: float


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


def listen(bag: Path | str, channel: str | None, out: Path | str, rate_hz: int = 48000,
           full_scale: float | None = None, window_s: tuple[float, float] | None = None,
           sound_transfer: Path | str | None = None, event: int | None = None) -> ListenResult:
    """Render a housing channel, or with ``sound_transfer`` the pressure at microphone ``channel``
    (default the set's first), of the bag to the WAV file ``out`` (module docstring).

    Args:
        rate_hz: 44100 or 48000.
        full_scale: signal at full scale (m/s^2 or Pa); default the resampled signal's peak in the
            window, rounded up to 1, 2 or 5 times a power of ten.
        window_s: (start, end) sim time to render; default the whole run.
        event: 1-based event window of the clunk table instead of ``window_s``.

    Raises:
        AnalysisError: unreadable bag or set, unknown channel or microphone (naming those there
            are), an event number out of range (naming how many there are), empty window.
        ValueError: a bad rate or full scale, ``window_s`` with ``event``, a signal that would clip.
    """
    out = Path(out)
    if rate_hz not in AUDIO_RATES_HZ:
        raise ValueError(f"--rate {rate_hz}: expected one of {', '.join(map(str, AUDIO_RATES_HZ))} Hz")
    if window_s is not None and event is not None:
        raise ValueError("--window and --event: give one of them")
    if out.exists():
        raise FileExistsError(f"{out}: output already exists; choose a new --out")
    series = housing_series_from_bag(bag)
    source_rate = 1.0 / series.sample_period_s
    if sound_transfer is None:
        if channel is None or channel not in series.channel_names:
            raise AnalysisError(f"{bag}: /housing/acceleration has no channel {channel!r} "
                                f"(channels: {', '.join(series.channel_names)})")
        y_all = resample(series.acceleration_m_s2[:, series.channel_names.index(channel)], source_rate, rate_hz)
        unit, quantity, transfer_text = "m/s^2", f"housing acceleration {channel}", ""
    else:
        from transmission_sim.sound.transfer import load_sound_transfer, pressure_at

        transfer = load_sound_transfer(sound_transfer)
        p = pressure_at(series, transfer, channel, rate_hz)
        y_all, channel = p.pressure_pa, p.microphone
        unit, quantity, transfer_text = "Pa", f"sound pressure {channel}", f"{transfer.name} ({sound_transfer})"
    t0 = float(series.time_s[0])
    record_end = float(series.time_s[-1]) + series.sample_period_s
    event_text = ""
    if event is not None:
        from transmission_sim.sound.table import event_windows

        windows = event_windows(bag)
        if not 1 <= event <= len(windows):
            raise AnalysisError(f"{bag}: --event {event}: the run has {len(windows)} event window(s)"
                                + (f" (1..{len(windows)}, listed by indices --sound)" if windows else ""))
        w = windows[event - 1]
        event_text = f"{event}: {w.kind} {w.element} {w.start_s:.4f}..{w.end_s:.4f} s"
        window_s = (max(t0, w.start_s - EVENT_CONTEXT_S), min(record_end, w.end_s + EVENT_CONTEXT_S))
    start, end = window_s if window_s is not None else (t0, record_end)
    return _write(out, y_all, rate_hz, t0, start, end, full_scale, unit=unit, quantity=quantity, channel=channel,
                  series=series, bag=str(bag), transfer=transfer_text, event=event_text)


def write_calibrated(out: Path, pressure: Any, start_s: float, end_s: float, series: HousingSeries, transfer: str,
                     event: str, bag: str) -> ListenResult:
    """The pressure of ``pressure`` (:class:`~transmission_sim.sound.transfer.Pressure`) in
    ``[start_s, end_s)`` (cut to the record) as a WAV with its calibration sidecar (``report --sound``)."""
    t0 = pressure.t0_s
    end = t0 + pressure.pressure_pa.size / pressure.rate_hz
    return _write(out, pressure.pressure_pa, pressure.rate_hz, t0, max(start_s, t0), min(end_s, end), None,
                  unit="Pa", quantity=f"sound pressure {pressure.microphone}", channel=pressure.microphone,
                  series=series, bag=bag, transfer=transfer, event=event)


def _write(out: Path, y_all: np.ndarray, rate_hz: int, t0: float, start: float, end: float,
           full_scale: float | None, *, unit: str, quantity: str, channel: str, series: HousingSeries, bag: str,
           transfer: str, event: str) -> ListenResult:
    """Cut ``y_all`` (sampled at ``rate_hz`` from ``t0``) to ``[start, end)``, write the WAV and its JSON."""
    i0 = max(0, int(math.ceil((start - t0) * rate_hz - 1e-9)))
    i1 = min(y_all.size, int(math.ceil((end - t0) * rate_hz - 1e-9)))
    if i1 <= i0:
        raise AnalysisError(f"{bag}: no /housing/acceleration sample in {start:g}..{end:g} s "
                            f"(the run covers {t0:g}..{t0 + y_all.size / rate_hz:g} s)")
    y = y_all[i0:i1]
    if full_scale is None:  # the resampled peak: band-limited interpolation can overshoot the samples
        full_scale = _round_up(float(np.max(np.abs(y))))
    if not full_scale > 0.0:
        raise ValueError(f"--full-scale {full_scale!r}: must be > 0 {unit}")
    cal = Calibration(full_scale, unit, quantity, rate_hz, 1.0 / series.sample_period_s, channel, bag, start, end,
                      series.frf_set, transfer, event)
    write_wav(out, y, rate_hz, full_scale)
    side = out.with_suffix(".json")
    tmp = side.with_name(f".{side.name}.partial-{os.getpid()}")
    tmp.write_text(json.dumps(asdict(cal), indent=2) + "\n")
    os.replace(tmp, side)
    return ListenResult(out, side, cal, float(np.max(np.abs(y))), float(np.sqrt(np.mean(y * y))))


def _round_up(peak: float) -> float:
    """1, 2 or 5 x 10^k at or above ``peak`` (a readable full scale); 1.0 for a silent channel."""
    if not peak > 0.0:
        return 1.0
    k = math.floor(math.log10(peak))
    for m in (1.0, 2.0, 5.0, 10.0):
        if m * 10.0**k >= peak:
            return m * 10.0**k
    return 10.0 ** (k + 1)  # pragma: no cover
