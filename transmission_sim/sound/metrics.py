"""Psychoacoustic metrics of a sound pressure signal (issue 15), through mosqito 1.2.1 (Apache-2.0).

- **Loudness**, ISO 532-1:2017 (Zwicker), free field: stationary ``N`` (sone) over the whole
  signal (``mosqito.loudness_zwst``) and time-varying ``N(t)`` (``mosqito.loudness_zwtv``, 2 ms
  steps), from which the maximum and the percentile loudness ``N5`` (exceeded 5 % of the time, the
  ISO 532-1 figure for time-varying sounds) are taken.
- **Sharpness**, DIN 45692:2009 (acum), from the stationary specific loudness
  (``mosqito.sharpness_din_st``).
- **Roughness** (asper), Daniel & Weber 1997 (``mosqito.roughness_dw``), the mean over its
  200 ms frames; NaN for a signal shorter than one frame.
- **Level** ``L_p = 10 log10(mean(p^2) / p0^2)``, p0 = 20 uPa (dB SPL).

The standards' reference cases hold within their tolerances (tests/sound/test_metrics.py): a
1 kHz tone at 40 dB SPL is 1 sone (ISO 532-1 definition of the sone), a critical-band noise at
1 kHz and 60 dB is 1 acum (DIN 45692 definition of the acum).

ISO 532-1 wants 48 kHz; :data:`METRICS_RATE_HZ` is what callers resample to
(:func:`transmission_sim.sound.render.resample`). The time-varying loudness has the standard's
temporal filters (a few hundred ms of memory): :func:`window_metrics` therefore takes the maximum
and N5 inside a window from N(t) of the whole record (:func:`loudness_series`), or, for a window
alone, from N(t) computed from ``pre_roll_s`` before it.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from typing import Final

import numpy as np
import numpy.typing as npt

__all__ = ["METRICS_RATE_HZ", "P_REF_PA", "PRE_ROLL_S", "SoundMetrics", "loudness_series", "sound_metrics", "spl_db",
           "window_metrics"]

METRICS_RATE_HZ: Final = 48000
"""Sample rate ISO 532-1 loudness is computed at (Hz)."""
P_REF_PA: Final = 2e-5
"""Reference sound pressure (Pa) of dB SPL."""
PRE_ROLL_S: Final = 0.2
"""Signal before an event window fed to the time-varying loudness (s): its filters settle."""
_ROUGHNESS_FRAME_S: Final = 0.2  # roughness_dw's frame length (mosqito default overlap 0.5)

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True)
class SoundMetrics:
    """Psychoacoustic metrics of one window of sound pressure (module docstring).

    Attributes:
        start_s, end_s: The window (s, sim time).
        spl_db: Equivalent level L_p (dB re 20 uPa).
        loudness_sone: Stationary loudness N over the window (sone, ISO 532-1 sec. 5).
        loudness_max_sone: Maximum of the time-varying loudness N(t) in the window (sone, ISO 532-1 sec. 6).
        loudness_n5_sone: N5, the loudness exceeded 5 % of the window (sone, ISO 532-1 sec. 6).
        sharpness_acum: Sharpness S (acum, DIN 45692) of the stationary specific loudness.
        roughness_asper: Roughness R (asper, Daniel & Weber), NaN for a window under 0.2 s.
    """

    start_s: float
    end_s: float
    spl_db: float
    loudness_sone: float
    loudness_max_sone: float
    loudness_n5_sone: float
    sharpness_acum: float
    roughness_asper: float


def spl_db(pressure_pa: FloatArray) -> float:
    """Equivalent sound pressure level 10 log10(mean(p^2) / p0^2) (dB SPL); -inf for silence."""
    ms = float(np.mean(np.square(pressure_pa))) if pressure_pa.size else 0.0
    return 10.0 * math.log10(ms / P_REF_PA**2) if ms > 0.0 else -math.inf


def _check(pressure_pa: FloatArray, fs_hz: float) -> FloatArray:
    p = np.asarray(pressure_pa, dtype=np.float64).reshape(-1)
    if fs_hz != METRICS_RATE_HZ:
        raise ValueError(f"sound metrics: sample rate {fs_hz:g} Hz, ISO 532-1 wants {METRICS_RATE_HZ} Hz "
                         "(resample first: transmission_sim.sound.render.resample)")
    if p.size < int(0.01 * fs_hz):
        raise ValueError(f"sound metrics: {p.size} samples, at least 10 ms needed")
    if not np.all(np.isfinite(p)):
        raise ValueError("sound metrics: the pressure has NaN or infinite samples")
    return p


def _stationary(p: FloatArray, fs_hz: float) -> tuple[float, float]:
    from mosqito.sq_metrics import loudness_zwst, sharpness_din_from_loudness

    n, n_specific, _ = loudness_zwst(p, fs_hz, field_type="free")  # ISO 532-1 sec. 5
    s = sharpness_din_from_loudness(n, n_specific, weighting="din")  # DIN 45692 eq. 1
    return float(n), float(s)


def _time_varying(p: FloatArray, fs_hz: float) -> tuple[FloatArray, FloatArray]:
    """N(t) (sone) and its times (s from the start of ``p``), ISO 532-1 sec. 6."""
    from mosqito.sq_metrics import loudness_zwtv

    n, _, _, t = loudness_zwtv(p, fs_hz, field_type="free")
    return np.asarray(n, dtype=np.float64), np.asarray(t, dtype=np.float64)


def _roughness(p: FloatArray, fs_hz: float) -> float:
    if p.size < int(_ROUGHNESS_FRAME_S * fs_hz):
        return math.nan
    from mosqito.sq_metrics import roughness_dw

    r, _, _, _ = roughness_dw(p, fs_hz)
    return float(np.mean(r))


def loudness_series(pressure_pa: FloatArray, fs_hz: float, t0_s: float = 0.0) -> tuple[FloatArray, FloatArray]:
    """Time-varying loudness N(t) (sone, ISO 532-1 sec. 6) of a whole record: (times s, N)."""
    p = _check(pressure_pa, fs_hz)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # mosqito's log10(0) of silent bands
        n_t, t = _time_varying(p, fs_hz)
    return t + t0_s, n_t


def window_metrics(pressure_pa: FloatArray, fs_hz: float, start_s: float, end_s: float,
                   t0_s: float = 0.0, loudness: tuple[FloatArray, FloatArray] | None = None,
                   pre_roll_s: float = PRE_ROLL_S) -> SoundMetrics:
    """Metrics of ``[start_s, end_s)`` of a pressure signal whose first sample is at ``t0_s``.

    Maximum and N5 are taken inside the window from ``loudness`` = (times, N(t)) of the record
    (:func:`loudness_series`, computed once for many windows), else from N(t) computed from
    ``start_s - pre_roll_s`` (or the first sample). Stationary loudness, sharpness, roughness and
    level are of the window's samples alone.

    Raises:
        ValueError: rate not :data:`METRICS_RATE_HZ`, a window under 10 ms or outside the signal,
            non-finite samples.
    """
    p = np.asarray(pressure_pa, dtype=np.float64).reshape(-1)
    i0 = max(0, int(round((start_s - t0_s) * fs_hz)))
    i1 = min(p.size, int(round((end_s - t0_s) * fs_hz)))
    window = _check(p[i0:i1], fs_hz)
    if loudness is None:
        j0 = max(0, i0 - int(round(pre_roll_s * fs_hz)))
        loudness = loudness_series(p[j0:i1], fs_hz, t0_s + j0 / fs_hz)
    t, n_t = loudness
    a, b = t0_s + i0 / fs_hz, t0_s + i1 / fs_hz
    inside = n_t[(t >= a - 1e-9) & (t < b)]
    if inside.size == 0:  # a window shorter than N(t)'s step: the nearest value
        inside = n_t[[int(np.argmin(np.abs(t - 0.5 * (a + b))))]]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # mosqito's log10(0) of silent bands
        n_st, sharp = _stationary(window, fs_hz)
        rough = _roughness(window, fs_hz)
    return SoundMetrics(
        start_s=a, end_s=b, spl_db=spl_db(window),
        loudness_sone=n_st, loudness_max_sone=float(np.max(inside)),
        loudness_n5_sone=float(np.percentile(inside, 95.0)),  # exceeded 5 % of the time
        sharpness_acum=sharp, roughness_asper=rough,
    )


def sound_metrics(pressure_pa: FloatArray, fs_hz: float, t0_s: float = 0.0) -> SoundMetrics:
    """:func:`window_metrics` of the whole signal."""
    p = np.asarray(pressure_pa, dtype=np.float64).reshape(-1)
    return window_metrics(p, fs_hz, t0_s, t0_s + p.size / fs_hz, t0_s=t0_s)
