"""NVH figures of a report: Campbell diagram, engine-order cuts and 1/3-octave band levels (issue 15).

Levels are in dB re 1e-6 m/s^2 (ISO 1683 reference acceleration), ``L = 20 log10(a_rms / a0)``.

- **Short-time spectra** (:func:`short_time_levels`): Hann windows of ``nperseg`` samples, 75 %
  overlap, scaled so that a sine of amplitude A shows its RMS ``A / sqrt(2)`` in its bin
  (``scipy.signal.spectrogram(..., scaling="spectrum")``, a power per bin).
- **Campbell diagram** (:func:`campbell`): those levels against the engine speed of each window
  (the crank speed at the window centre, rpm) and frequency for a run-up
  (:attr:`EngineTrack.is_run_up`), with the engine orders drawn as the lines ``f = k n / 60`` on a log frequency axis, each row the largest bin of a log-spaced band
  (:func:`log_bands`); otherwise (a constant speed, a shift: the speed goes up and down) against
  time, the order lines following the speed.
- **Order cuts** (:func:`order_cut_levels`): the level of order k in each window, the power of
  the density spectrum summed over the bins within +-1.5 bins of ``k n / 60`` times the bin width
  (the Hann main lobe is 4 bins wide: a sine keeps its RMS within 0.1 dB wherever it falls between
  bins), against engine speed or time as the Campbell.
- **1/3-octave bands** (:func:`third_octave_levels`): base-10 bands (IEC 61260-1), centre
  ``f_m = 1000 * 10^(b/10)``, edges ``f_m * 10^(+-1/20)``; the band level is the power of the Welch
  spectrum summed over the band (bins whose centre lies in the band), for the bands that lie
  wholly below the Nyquist frequency and above ``2 df``.

The engine orders are those of the scenario (:func:`engine_orders`): the orders of its engine
harmonics, else ``j z`` of its firing-torque elements (z firings per revolution).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Final

import numpy as np
import numpy.typing as npt
from matplotlib.figure import Figure

from transmission_sim.report.figures import RPM_PER_RAD_S, line_style, new_figure, place_legend

__all__ = ["A_REF_M_S2", "MIN_SPAN_RPM", "EngineTrack", "campbell", "engine_orders", "engine_track",
           "order_cut_levels", "order_cuts",
           "short_time_levels", "third_octave_bands", "third_octave_figure", "third_octave_levels"]

A_REF_M_S2: Final = 1e-6
"""Reference acceleration of the levels (m/s^2, ISO 1683)."""
MIN_SPAN_RPM: Final = 100.0
"""Least engine-speed span of a run-up, drawn against speed (rpm); other runs are drawn against time."""
MAX_ORDERS: Final = 3
CAMPBELL_BANDS: Final = 240
"""Log-spaced frequency rows of a Campbell diagram."""

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True)
class EngineTrack:
    """The engine speed of a run and the orders to mark.

    Attributes:
        body: The engine body (the scenario's ``engine.body``).
        time_s: Step-end times (s).
        speed_rpm: Its speed at those times (rpm).
        orders: Engine orders to draw (per crank revolution), at most :data:`MAX_ORDERS`.
    """

    body: str
    time_s: FloatArray
    speed_rpm: FloatArray
    orders: tuple[float, ...]

    def speed_at(self, t: FloatArray) -> FloatArray:
        return np.interp(t, self.time_s, self.speed_rpm)

    @property
    def span_rpm(self) -> float:
        return float(np.max(self.speed_rpm) - np.min(self.speed_rpm)) if self.speed_rpm.size else 0.0

    @property
    def is_run_up(self) -> bool:
        """A run-up or run-down: the speed spans :data:`MIN_SPAN_RPM` or more and moves one way
        (50 samples over the run, steps back of at most 2 % of the span allowed)."""
        span = self.span_rpm
        if span < MIN_SPAN_RPM:
            return False
        d = np.diff(np.interp(np.linspace(self.time_s[0], self.time_s[-1], 50), self.time_s, self.speed_rpm))
        return bool(np.all(d >= -0.02 * span) or np.all(d <= 0.02 * span))


def engine_orders(scenario: Any) -> tuple[float, ...]:
    """The firing orders of a scenario (module docstring), lowest first, at most :data:`MAX_ORDERS`."""
    orders = sorted({float(h.order) for h in scenario.engine.harmonics if h.amplitude_nm != 0.0})
    if not orders:
        z = sorted({float(c.firings_per_revolution) for c in scenario.model.couplings
                    if hasattr(c, "firings_per_revolution")})
        orders = sorted({j * zz for zz in z for j in (1, 2, 3)})
    return tuple(orders[:MAX_ORDERS])


def short_time_levels(x: FloatArray, fs_hz: float, nperseg: int,
                      density: bool = False) -> tuple[FloatArray, FloatArray, FloatArray]:
    """(f Hz, window-centre times s from the first sample, power per bin) of ``x``: the RMS^2 of a
    sine in its bin ((m/s^2)^2), or with ``density`` the power spectral density ((m/s^2)^2/Hz)."""
    from scipy.signal import spectrogram

    f, t, sxx = spectrogram(x, fs=fs_hz, window="hann", nperseg=nperseg, noverlap=nperseg * 3 // 4,
                            scaling="density" if density else "spectrum", mode="psd")
    return f, t, np.maximum(sxx, 0.0)


def _db(rms: FloatArray) -> FloatArray:
    return 20.0 * np.log10(np.maximum(rms, A_REF_M_S2 * 1e-6) / A_REF_M_S2)


def _nperseg(n: int, fs_hz: float) -> int:
    """About 0.1 s windows (a power of two), at least 16 and at most n // 4 samples."""
    want = 2 ** int(round(math.log2(max(16.0, 0.1 * fs_hz))))
    return int(max(16, min(want, 2 ** int(math.log2(max(n // 4, 16))))))


def log_bands(f: FloatArray, power: FloatArray, n_bands: int = CAMPBELL_BANDS) -> tuple[FloatArray, FloatArray]:
    """(band edges Hz, peak power per band) of spectra ``power`` (n_f, n_t) on log-spaced bands
    from ``max(2 df, 10 Hz)`` to the last bin: the largest bin of each band (a band narrower than
    the bin spacing takes the next bin), so tones keep their level and no row aliases on screen."""
    df = f[1] - f[0]
    edges = np.geomspace(max(2.0 * df, 10.0), f[-1], n_bands + 1)
    start = np.minimum(np.searchsorted(f, edges[:-1]), f.size - 1)
    return edges, np.maximum.reduceat(power, start, axis=0)[: n_bands]


def campbell(x: FloatArray, fs_hz: float, t0_s: float, engine: EngineTrack, title: str) -> Figure:
    """Campbell diagram (module docstring) of the series ``x`` sampled at ``fs_hz`` from ``t0_s``,
    on a log frequency axis (the engine orders at tens of Hz and the rattle at kHz both show)."""
    nper = _nperseg(x.size, fs_hz)
    f, t, power = short_time_levels(x, fs_hz, nper)
    t = t + t0_s
    edges, peak = log_bands(f, power)
    db = _db(np.sqrt(peak))
    fig, ax = new_figure()
    top = float(np.max(db)) if db.size else 0.0
    rpm = engine.speed_at(t)
    by_speed = engine.is_run_up
    if by_speed:  # windows in time order; the x edges want increasing speed
        order = np.argsort(rpm, kind="stable")
        x_centres, values = rpm[order], db[:, order]
        x_line = np.linspace(float(np.min(rpm)), float(np.max(rpm)), 50)
        y_lines = [(x_line, k * x_line / 60.0) for k in engine.orders]
        ax.set_xlabel(f"engine speed, {engine.body} (rpm)")
    else:
        x_centres, values = t, db
        y_lines = [(t, k * rpm / 60.0) for k in engine.orders]
        ax.set_xlabel("time (s)")
    x_edges = np.concatenate([[x_centres[0]], 0.5 * (x_centres[1:] + x_centres[:-1]), [x_centres[-1]]])
    mesh = ax.pcolormesh(x_edges, edges, values, shading="flat", cmap="magma", vmin=top - 60.0, vmax=top,
                         rasterized=True)
    for k, (xs, ys) in zip(engine.orders, y_lines, strict=True):
        ax.plot(xs, ys, color="w", lw=0.9, ls="--")
        ax.annotate(f"{k:g}", xy=(xs[-1], ys[-1]), xytext=(2, 0), textcoords="offset points", color="k",
                    fontsize=8, ha="left", va="center", annotation_clip=False)
    ax.set_yscale("log")
    ax.set_ylim(edges[0], edges[-1])
    fig.colorbar(mesh, ax=ax, label="peak bin level (dB re 1e-6 m/s^2)")
    against = "engine speed" if by_speed else f"time (engine {np.min(rpm):.0f}-{np.max(rpm):.0f} rpm)"
    orders = ", engine orders dashed" if engine.orders else ""
    ax.set_title(f"{title}: Campbell against {against}{orders} ({nper}-sample Hann)", fontsize=10)
    ax.set_ylabel("frequency (Hz)")
    return fig


def order_cut_levels(x: FloatArray, fs_hz: float, t0_s: float, engine: EngineTrack,
                     nperseg: int | None = None) -> tuple[FloatArray, FloatArray, FloatArray]:
    """(window-centre times s, engine speed rpm there, levels dB re 1e-6 m/s^2 of shape
    (n_orders, n_windows)) of ``x`` (module docstring)."""
    nper = _nperseg(x.size, fs_hz) if nperseg is None else nperseg
    f, t, psd = short_time_levels(x, fs_hz, nper, density=True)
    t = t + t0_s
    rpm = engine.speed_at(t)
    df = f[1] - f[0]
    levels = np.empty((len(engine.orders), t.size))
    for o, k in enumerate(engine.orders):
        near = np.abs(f[:, None] - (k * rpm / 60.0)[None, :]) <= 1.5 * df  # +-1.5 bins: the Hann main lobe
        levels[o] = _db(np.sqrt(np.sum(np.where(near, psd, 0.0), axis=0) * df))
    return t, rpm, levels


def order_cuts(channels: Sequence[tuple[str, FloatArray]], fs_hz: float, t0_s: float, engine: EngineTrack,
               title: str) -> Figure:
    """Level of each engine order against engine speed (or time) for each named series."""
    fig, ax = new_figure()
    by_speed = engine.is_run_up
    n_lines = len(channels) * len(engine.orders)
    for c, (name, x) in enumerate(channels):
        t, rpm, levels = order_cut_levels(x, fs_hz, t0_s, engine)
        x_axis = rpm if by_speed else t
        order = np.argsort(x_axis, kind="stable")
        for o, k in enumerate(engine.orders):  # one look per line (colour, then dash)
            ax.plot(x_axis[order], levels[o][order], lw=1.0, label=f"order {k:g}, {name}",
                    **line_style(o * len(channels) + c, n_lines))
    ax.set_xlabel(f"engine speed, {engine.body} (rpm)" if by_speed else "time (s)")
    ax.set_ylabel("order level (dB re 1e-6 m/s^2)")
    ax.set_title(f"{title}: engine-order cuts (+-1.5 bins of k n / 60)", fontsize=10)
    ax.grid(True, alpha=0.3)
    place_legend(ax)
    return fig


def third_octave_bands(f_max_hz: float, f_min_hz: float = 10.0) -> tuple[FloatArray, FloatArray, FloatArray]:
    """(exact centres, lower edges, upper edges) (Hz) of the base-10 1/3-octave bands within
    [f_min_hz, f_max_hz] (IEC 61260-1: f_m = 1000 * 10^(b/10), edges f_m * 10^(+-1/20))."""
    b = np.arange(math.ceil(10.0 * math.log10(f_min_hz / 1000.0)), math.floor(10.0 * math.log10(f_max_hz / 1000.0)) + 1)
    fm = 1000.0 * 10.0 ** (b / 10.0)
    lo, hi = fm * 10.0 ** (-1.0 / 20.0), fm * 10.0 ** (1.0 / 20.0)
    keep = (lo >= f_min_hz) & (hi <= f_max_hz)
    return fm[keep], lo[keep], hi[keep]


def third_octave_levels(x: FloatArray, fs_hz: float) -> tuple[FloatArray, FloatArray]:
    """(band centres Hz, band levels dB re 1e-6 m/s^2) of ``x`` (module docstring)."""
    from scipy.signal import welch

    nper = int(min(x.size, 2 ** int(math.log2(max(16.0, fs_hz)))))  # about 1 Hz resolution
    f, pxx = welch(x, fs=fs_hz, window="hann", nperseg=nper, scaling="density")
    df = f[1] - f[0]
    fm, lo, hi = third_octave_bands(0.5 * fs_hz, max(2.0 * df, 10.0))
    levels = np.array([float(np.sum(pxx[(f >= a) & (f < b)]) * df) for a, b in zip(lo, hi, strict=True)])
    return fm, _db(np.sqrt(levels))


def _band_label(fm: float) -> str:
    """Nominal-looking label of an exact band centre (3 significant digits)."""
    return f"{fm / 1000:.3g}k" if fm >= 1000 else f"{fm:.3g}"


def third_octave_figure(channels: Sequence[tuple[str, FloatArray]], fs_hz: float, title: str) -> Figure:
    """Grouped bars: one group per 1/3-octave band, one bar per channel."""
    fig, ax = new_figure()
    bands = None
    width = 0.8 / max(len(channels), 1)
    for c, (name, x) in enumerate(channels):
        fm, db = third_octave_levels(x, fs_hz)
        bands = fm
        ax.bar(np.arange(fm.size) - 0.4 + (c + 0.5) * width, db, width, label=name)
    if bands is not None:
        step = max(1, bands.size // 20)
        ax.set_xticks(np.arange(bands.size)[::step], [_band_label(v) for v in bands[::step]], fontsize=7)
    ax.set_xlabel("1/3-octave band centre (Hz)")
    ax.set_ylabel("band level (dB re 1e-6 m/s^2)")
    ax.set_title(f"{title}: 1/3-octave band levels (IEC 61260-1 base-10 bands, from a Welch spectrum)", fontsize=10)
    ax.grid(True, axis="y", alpha=0.3)
    place_legend(ax)
    return fig


def engine_track(series: Any, body: str, orders: tuple[float, ...]) -> EngineTrack | None:
    """The :class:`EngineTrack` of ``body`` in a DrivelineSeries; ``None`` when the body is absent."""
    if body not in series.body_names or series.step_time_s.size < 2:
        return None
    j = series.body_names.index(body)
    return EngineTrack(body, np.asarray(series.step_time_s, dtype=float),
                       np.asarray(series.speed_rad_s[:, j], dtype=float) * RPM_PER_RAD_S, orders)
