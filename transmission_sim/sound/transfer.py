"""Sound transfer: housing acceleration -> microphone pressure through tabulated FRFs (issue 15).

A sound-transfer set is read like a measured housing FRF table (CSV or Universal File dataset 58,
:func:`transmission_sim.model.frf_io.load_frf_table`, format in docs/housing_frf.md), with other
meanings: the inputs are ``/housing/acceleration`` channels (m/s^2), the outputs are microphones,
and each value is a complex transfer ``H = p / a`` (Pa per m/s^2, time dependence ``exp(+i w t)``).
The shipped sets ``config/sound/synthetic_sound_*.csv`` are SYNTHETIC (docs/sound.md): each housing
face radiates as a baffled piston in its low-frequency limit.

The pressure at microphone m, by multiplication in the frequency domain over the whole
record (each channel first resampled band-limited to ``rate_hz``)::

    P_m(f_k) = sum_i H_mi(f_k) A_i(f_k),   A_i = rfft(a_i, N),   p_m = irfft(P_m, N)[:n]
    N >= n + max(n, rate_hz * PAD_S)       zero padding: the circular convolution is a linear one
                                           for responses shorter than the padding
    H_mi(f_k): re and im interpolated linearly in f; held at the table's first and last values
    P_m(0) = 0                             a constant acceleration makes no sound

Holding the last value above the table's band only matters up to the bag's Nyquist frequency
(the resampled acceleration has no content above it).
Channels of the bag that the set does not name are not
used (:attr:`Pressure.channels` lists those that were); a channel the set needs and the bag lacks
is an error naming both.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Final

import numpy as np
import numpy.typing as npt
from scipy.fft import next_fast_len

from transmission_sim.analysis.clunk import HousingSeries
from transmission_sim.analysis.errors import AnalysisError
from transmission_sim.model.frf_io import FrfTable, load_frf_table
from transmission_sim.model.housing import HousingError

__all__ = ["PAD_S", "Pressure", "load_sound_transfer", "pressure_at"]

PAD_S: Final = 0.5
"""Least zero padding of the record (s): a transfer whose response lasts longer wraps around."""

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True)
class Pressure:
    """Sound pressure at one microphone.

    Attributes:
        pressure_pa: (n,) samples (Pa).
        rate_hz: Sample rate (Hz).
        t0_s: Time of the first sample (s, sim time).
        microphone: The set's output name.
        transfer: The set's name (``synthetic...`` = not measured) and ``file``.
        channels: The housing channels used, in the set's input order.
    """

    pressure_pa: FloatArray
    rate_hz: int
    t0_s: float
    microphone: str
    transfer: str
    channels: tuple[str, ...]

    @property
    def is_synthetic(self) -> bool:
        return self.transfer.startswith("synthetic")


def load_sound_transfer(path: str | Path) -> FrfTable:
    """Read a sound-transfer set (module docstring).

    Raises:
        AnalysisError: the file cannot be read or is invalid (the message names the file and the
            item, as :class:`~transmission_sim.model.housing.HousingError` does).
    """
    try:
        return load_frf_table(path)
    except HousingError as err:
        raise AnalysisError(f"sound transfer: {err}") from err


def pressure_at(series: HousingSeries, transfer: FrfTable, microphone: str | None = None,
                rate_hz: int = 48000) -> Pressure:
    """The pressure at ``microphone`` (default the set's first output) from the housing channels.

    Raises:
        AnalysisError: unknown microphone (naming the set's), a channel the set needs missing from
            the series (naming both lists), no exact resampling ratio to ``rate_hz``.
    """
    from transmission_sim.sound.render import resample

    mic = transfer.outputs[0] if microphone is None else microphone
    if mic not in transfer.outputs:
        raise AnalysisError(f"{transfer.file}: no microphone {mic!r} (outputs: {', '.join(transfer.outputs)})")
    missing = [c for c in transfer.inputs if c not in series.channel_names]
    if missing:
        raise AnalysisError(f"{transfer.file}: input channel(s) {', '.join(missing)} not in /housing/acceleration "
                            f"(channels: {', '.join(series.channel_names)})")
    o = transfer.outputs.index(mic)
    source_rate = 1.0 / series.sample_period_s
    try:
        a = np.stack([resample(series.acceleration_m_s2[:, series.channel_names.index(c)], source_rate, rate_hz)
                      for c in transfer.inputs])
    except ValueError as err:
        raise AnalysisError(f"sound transfer {transfer.file}: {err}") from err
    n = a.shape[1]
    size = next_fast_len(n + max(n, int(rate_hz * PAD_S)), real=True)
    f = np.fft.rfftfreq(size, 1.0 / rate_hz)
    spectrum = np.zeros(f.size, dtype=complex)
    for i in range(len(transfer.inputs)):
        path = transfer.inertance_m_s2_n[:, o, i]
        h = np.interp(f, transfer.frequency_hz, path.real) + 1j * np.interp(f, transfer.frequency_hz, path.imag)
        spectrum += h * np.fft.rfft(a[i], size)
    spectrum[0] = 0.0
    p = np.fft.irfft(spectrum, size)[:n]
    return Pressure(p, rate_hz, float(series.time_s[0]), mic, transfer.name, transfer.inputs)
