"""Housing acceleration from gear-mesh forces through inertance FRFs (seed 000, eq. 4-6).

Pure numpy; no ROS import. This is the vertical slice of the second step of the two-step method of
seed 000: the inputs are the gear-mesh forces along the line of action (``mesh_force_n`` of
``DrivelineState``, N, batched [sample][mesh]) instead of bearing reactions, and the FRFs come from
a small modal description instead of measured/FEM data.

Equations
---------
**Inertance of one input-output path** (a sum of damped modes, receptance times -w^2)::

    A(f) = sum_r  -w^2 * A_r / (w_r^2 - w^2 + 2 i zeta_r w_r w),   w = 2 pi f,  w_r = 2 pi f_r

with ``f_r = natural_frequency_hz`` (Hz), ``zeta_r = damping_ratio`` (-), ``A_r =
modal_constant_m_s2_n`` ((m/s^2)/N), time dependence ``exp(+i w t)``. For one mass ``m`` on a
spring-damper, ``A_r = 1/m``. ``A(0) = 0`` (a static force gives no acceleration) and ``A(f) ->
sum_r A_r`` far above the modes (mass line).

**Continuous impulse response** of the same path (inverse Laplace transform of A(s), t >= 0)::

    a_imp(t) = sum_r A_r * ( delta(t)
                             - exp(-s_r t) * (2 s_r cos(w_d t) + (w_r^2 - 2 s_r^2) / w_d * sin(w_d t)) )

with ``s_r = zeta_r w_r``, ``w_d = w_r sqrt(1 - zeta_r^2)`` (:func:`modal_impulse_response`).

**Discrete impulse response by IFFT** (000 eq. 5, :func:`impulse_responses`). With the output
sample period ``dt`` and ``N = 2 * taps``::

    H_k = A(k / (N dt)),  k = 0 .. N/2      (rfft grid)
    H_0 = 0                                  DC: inertance is zero at DC (set exactly)
    H_{N/2} = Re A(1 / (2 dt))               Nyquist bin must be real for a real h
    g = irfft(H, N)                          g[n] ~ dt * a_imp(n dt), band limited, period N dt
    h[n] = g[n] * w[n],  n = 0 .. taps-1     causal part; w = 1, then a half-Hann taper over the
                                             last taps // 8 samples (no truncation step)
    h[0] -= sum(h)                           DC gain exactly 0 again (see "causality" below)

``h`` has units (m/s^2)/N per sample: ``a[n] = sum_k h[k] F[n-k]`` (000 eq. 6 as a sum).

**Causality / wrap-around.** The IFFT on a grid of ``N = 2 taps`` points is periodic with period
``N dt``. Its first half is the causal response; the causal tail beyond ``taps`` is required to have
decayed (each mode's envelope ``exp(-s_r t)`` at the start of the taper must be <= 1e-3, else
:class:`HousingError` asking for more taps), so the wrapped tail is negligible. The second half
holds the *non-causal* part of the band-limited response: because an inertance does not fall off
at high frequency, the continuous response has a jump ``-2 sum_r zeta_r w_r A_r`` at ``t = 0+``,
and band-limiting a jump leaves a Gibbs pre-ringing at negative lags, alternating, decaying like
``1/|n|``, whose first sample is ~0.1-0.2 of the per-sample jump ``2 zeta_r w_r dt A_r``. A streaming estimator cannot use future forces, so the second
half is dropped and its sum folded into ``h[0]`` (the last step above), which keeps the static
gain exactly 0 (the large mean mesh force must not produce a mean acceleration). The price is a
small error that grows with ``zeta_r f_r dt`` and towards Nyquist: for a 2 kHz, 3 % mode at 20 kHz,
|H_fir/A - 1| ~ 2e-4 at resonance, ~4e-3 at 1 kHz, ~6e-3 at 5 kHz; for a 5 kHz, 5 % mode ~5e-3 at
resonance and ~2 % off resonance. Against the exact response to a band-limited force (0-4 kHz,
tests/housing/test_lsim.py) the relative RMS error is 3e-4 (1 kHz, 2 %) to 6e-4 (1.5 kHz, 3 %).
This is still far better than a first-order-hold discretisation on the same grid (~(w dt)^2/12,
3 % at 2 kHz). Raise the output rate if that matters.

**Limits.** Every mode must lie within the band the sample rate represents: upper half-power
frequency ``f_r (1 + zeta_r) < 1 / (2 dt)``, else :class:`HousingError`. ``0 < zeta_r < 1``.

**MISO convolution** (000 eq. 4 and 6): output channel ``o`` at sample ``n``::

    a_o[n] = sum_i sum_{k=0}^{taps-1} h[k, o, i] F_i[n - k]          F_i[m] = 0 for m < 0

:class:`HousingEstimator` does it per exchange-step batch (streaming, partitioned overlap-save,
``model/convolution.py``); :func:`housing_acceleration` does it offline for a whole record (one
FFT, the same numbers to round-off).

**Force inputs.** An FRF input names either a gear mesh of the model (its line-of-action force
``mesh_force_n``; the vertical slice of seed 004) or one housing-frame component of a bearing
reaction, ``<bearing>_x``, ``<bearing>_y``, ``<bearing>_z`` (000's method: ``/driveline/bearing_forces``
from the shaft statics of ``model/bearings.py``, forces on the housing). :func:`force_input_names`
lists both kinds for a model and :func:`force_columns` stacks the arrays in that order.

FRF set file (YAML)
-------------------
::

    name: synthetic_mt_housing           # "synthetic..." = not measured (HousingAcceleration.msg)
    description: SYNTHETIC, NOT MEASURED ...
    source: free text                    # optional
    inputs: [headset, gear_3rd, gear_unloaded]   # force inputs: gear meshes or <bearing>_x|y|z
    outputs: [p1_x, p1_y, p1_z]                   # acceleration channels (m/s^2)
    paths:                                        # exactly one per (input, output) pair
      - input: headset
        output: p1_x
        modes:                                    # may be [] (no transfer)
          - {natural_frequency_hz: 1420.0, damping_ratio: 0.03, modal_constant_m_s2_n: 0.021}

Every error is a :class:`HousingError` whose message is ``"<file>: <key>: <problem>"``.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import yaml

from .convolution import PartitionedConvolver

if TYPE_CHECKING:
    from .frf_io import FrfTable

__all__ = [
    "DEFAULT_TAPS",
    "causal_fir",
    "AXES",
    "FrfPath",
    "FrfSet",
    "HousingError",
    "HousingEstimator",
    "HousingMode",
    "force_columns",
    "force_input_names",
    "frf_set_from_mapping",
    "housing_acceleration",
    "impulse_responses",
    "load_frf_set",
    "modal_impulse_response",
    "modal_inertance",
]

DEFAULT_TAPS = 2048
"""Default impulse-response length (samples): 102.4 ms at 20 kHz."""

TAPER_FRACTION = 8
"""The half-Hann taper covers the last ``taps // TAPER_FRACTION`` samples of the response."""

DECAY_LIMIT = 1.0e-3
"""Largest modal envelope ``exp(-zeta w_r t)`` allowed at the start of the taper (-)."""

_MEMORY = "<memory>"


class HousingError(Exception):
    """An invalid FRF set, estimator argument or force batch.

    ``str(err)`` is ``"<file>: <key>: <problem>"``, e.g.
    ``"config/frf/x.yaml: paths[3].modes[0].damping_ratio: must be in (0, 1), got 1.5"``.
    The parts are kept as attributes ``file``, ``key`` and ``problem``.
    """

    def __init__(self, file: object, key: str, problem: str) -> None:
        self.file = str(file)
        self.key = key
        self.problem = problem
        super().__init__(f"{self.file}: {key}: {problem}")


# ----------------------------------------------------------------------------------------------
# Records
# ----------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class HousingMode:
    """One damped housing mode of one input-output path.

    Attributes:
        natural_frequency_hz: undamped natural frequency f_r (Hz), > 0.
        damping_ratio: viscous damping ratio zeta_r (-), in (0, 1).
        modal_constant_m_s2_n: modal constant A_r ((m/s^2)/N), finite, any sign.
    """

    natural_frequency_hz: float
    damping_ratio: float
    modal_constant_m_s2_n: float


@dataclass(frozen=True)
class FrfPath:
    """The inertance from one force input to one acceleration output, as a sum of modes."""

    input: str
    output: str
    modes: tuple[HousingMode, ...]
    key: str = ""
    """Key path of this entry in its file (e.g. ``paths[4]``), for error messages."""


@dataclass(frozen=True)
class FrfSet:
    """A validated FRF set: names, channels and one modal inertance per (input, output) pair.

    Attributes:
        name: set name; names starting with ``synthetic`` are not measured.
        description: free text.
        source: where the numbers come from (free text, may be empty).
        file: the file it was loaded from (``<memory>`` if built from a mapping).
        inputs: force input names (gear meshes or ``<bearing>_x|y|z``), file order.
        outputs: acceleration channel names, file order.
        paths: ``paths[o][i]`` is the path from ``inputs[i]`` to ``outputs[o]``.
    """

    name: str
    description: str
    source: str
    file: str
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]
    paths: tuple[tuple[FrfPath, ...], ...]

    @property
    def is_synthetic(self) -> bool:
        """True for a set whose name marks it as not measured."""
        return self.name.startswith("synthetic")

    def path(self, input_name: str, output_name: str) -> FrfPath:
        """The path from ``input_name`` to ``output_name``."""
        return self.paths[self.outputs.index(output_name)][self.inputs.index(input_name)]

    def inertance(self, frequency_hz: np.ndarray) -> np.ndarray:
        """Complex inertance ((m/s^2)/N) at ``frequency_hz``, shape (n_freq, n_outputs, n_inputs)."""
        f = np.asarray(frequency_hz, dtype=float).reshape(-1)
        out = np.zeros((f.size, len(self.outputs), len(self.inputs)), dtype=complex)
        for o, row in enumerate(self.paths):
            for i, p in enumerate(row):
                out[:, o, i] = modal_inertance(p.modes, f)
        return out


# ----------------------------------------------------------------------------------------------
# Modal formulas
# ----------------------------------------------------------------------------------------------


def modal_inertance(modes: Sequence[HousingMode], frequency_hz: np.ndarray) -> np.ndarray:
    """Inertance ``A(f) = sum_r -w^2 A_r / (w_r^2 - w^2 + 2 i zeta_r w_r w)`` ((m/s^2)/N).

    Args:
        modes: the modes of one path.
        frequency_hz: frequencies f (Hz), any shape.

    Returns:
        Complex array of the shape of ``frequency_hz``.
    """
    w = 2.0 * np.pi * np.asarray(frequency_hz, dtype=float)
    out = np.zeros(w.shape, dtype=complex)
    for m in modes:
        wr = 2.0 * np.pi * m.natural_frequency_hz
        out += -(w**2) * m.modal_constant_m_s2_n / (wr**2 - w**2 + 2j * m.damping_ratio * wr * w)
    return out


def modal_impulse_response(
    modes: Sequence[HousingMode], time_s: np.ndarray
) -> tuple[float, np.ndarray]:
    """Analytic acceleration impulse response of a modal inertance.

    ``a_imp(t) = D delta(t) + s(t)`` with feedthrough ``D = sum_r A_r`` and, for ``t >= 0``,
    ``s(t) = -sum_r A_r exp(-s_r t) (2 s_r cos(w_d t) + (w_r^2 - 2 s_r^2) / w_d sin(w_d t))``,
    ``s_r = zeta_r w_r``, ``w_d = w_r sqrt(1 - zeta_r^2)``; ``s(t) = 0`` for ``t < 0``.

    Args:
        modes: the modes of one path.
        time_s: times t (s), any shape.

    Returns:
        ``(D, s)``: D in (m/s^2)/N (weight of the Dirac pulse), s(t) in (m/s^2)/(N s). At t = 0 the
        right-hand limit s(0+) is returned.
    """
    t = np.asarray(time_s, dtype=float)
    smooth = np.zeros(t.shape)
    causal = t >= 0.0
    tc = np.where(causal, t, 0.0)
    feedthrough = 0.0
    for m in modes:
        wr = 2.0 * np.pi * m.natural_frequency_hz
        sr = m.damping_ratio * wr
        wd = wr * math.sqrt(1.0 - m.damping_ratio**2)
        a = m.modal_constant_m_s2_n
        feedthrough += a
        oscillation = 2.0 * sr * np.cos(wd * tc) + (wr**2 - 2.0 * sr**2) / wd * np.sin(wd * tc)
        smooth -= a * np.exp(-sr * tc) * oscillation
    return feedthrough, np.where(causal, smooth, 0.0)


# ----------------------------------------------------------------------------------------------
# Loading and validation
# ----------------------------------------------------------------------------------------------

_TOP_KEYS = {"name", "description", "source", "inputs", "outputs", "paths"}
_PATH_KEYS = {"input", "output", "modes"}
_MODE_KEYS = {"natural_frequency_hz", "damping_ratio", "modal_constant_m_s2_n"}


class _Loader(yaml.SafeLoader):
    """SafeLoader with YAML 1.2 floats (``2e-2`` is a float, not a string as in YAML 1.1)."""


_Loader.yaml_implicit_resolvers = {
    k: [(tag, rx) for tag, rx in v if tag != "tag:yaml.org,2002:float"]
    for k, v in yaml.SafeLoader.yaml_implicit_resolvers.items()
}
_Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(
        r"""^(?:[-+]?(?:[0-9][0-9_]*)(?:\.[0-9_]*)?(?:[eE][-+]?[0-9]+)?
        |[-+]?\.[0-9_]+(?:[eE][-+]?[0-9]+)?
        |[-+]?\.(?:inf|Inf|INF)
        |\.(?:nan|NaN|NAN))$""",
        re.X,
    ),
    list("-+0123456789."),
)


def load_frf_set(path: str | Path) -> FrfSet | FrfTable:
    """Read and validate one FRF set: a modal YAML file (format in the module docstring) or a
    measured table, ``.csv`` or Universal File ``.uff``/``.unv``/``.uf`` (model/frf_io.py,
    docs/housing_frf.md).

    Raises:
        HousingError: unreadable file, invalid YAML, or any invalid key (message names the file,
            the key path and the problem).
    """
    from .frf_io import CSV_SUFFIXES, UFF_SUFFIXES, load_frf_table  # frf_io imports this module

    if Path(path).suffix.lower() in CSV_SUFFIXES + UFF_SUFFIXES:
        return load_frf_table(path)
    try:
        text = Path(path).read_text(encoding="utf-8")
    except OSError as err:
        raise HousingError(path, "<file>", f"cannot read: {err.strerror or err}") from err
    try:
        raw = yaml.load(text, Loader=_Loader)  # noqa: S506 - SafeLoader subclass
    except yaml.YAMLError as err:
        raise HousingError(path, "<file>", f"invalid YAML: {err}") from err
    return frf_set_from_mapping(raw, file=str(path))


def frf_set_from_mapping(raw: object, file: str = _MEMORY) -> FrfSet:
    """Validate an already parsed FRF set mapping; ``file`` is used in error messages."""
    top = _mapping(raw, file, "<root>", _TOP_KEYS, required=_TOP_KEYS - {"source"})
    name = _text(top["name"], file, "name")
    description = _text(top["description"], file, "description")
    source = _text(top.get("source", ""), file, "source", allow_empty=True)
    inputs = _names(top["inputs"], file, "inputs")
    outputs = _names(top["outputs"], file, "outputs")

    raw_paths = top["paths"]
    if not isinstance(raw_paths, list):
        raise HousingError(file, "paths", f"expected a list, got {type(raw_paths).__name__}")
    table: dict[tuple[str, str], FrfPath] = {}
    for j, entry in enumerate(raw_paths):
        key = f"paths[{j}]"
        e = _mapping(entry, file, key, _PATH_KEYS, required=_PATH_KEYS)
        inp = _text(e["input"], file, f"{key}.input")
        out = _text(e["output"], file, f"{key}.output")
        if inp not in inputs:
            known = ", ".join(inputs)
            raise HousingError(file, f"{key}.input", f"unknown input {inp!r} (inputs: {known})")
        if out not in outputs:
            known = ", ".join(outputs)
            raise HousingError(file, f"{key}.output", f"unknown output {out!r} (outputs: {known})")
        if (inp, out) in table:
            raise HousingError(file, key, f"second path {inp} -> {out} (first: {table[(inp, out)].key})")
        raw_modes = e["modes"]
        if not isinstance(raw_modes, list):
            raise HousingError(file, f"{key}.modes", f"expected a list, got {type(raw_modes).__name__}")
        modes = tuple(_mode(m, file, f"{key}.modes[{r}]") for r, m in enumerate(raw_modes))
        table[(inp, out)] = FrfPath(inp, out, modes, key)
    missing = [f"{i} -> {o}" for o in outputs for i in inputs if (i, o) not in table]
    if missing:
        raise HousingError(file, "paths", "missing paths (give modes: [] for none): " + ", ".join(missing))
    paths = tuple(tuple(table[(i, o)] for i in inputs) for o in outputs)
    return FrfSet(name, description, source, file, inputs, outputs, paths)


def _mapping(
    raw: object, file: str, key: str, allowed: set[str], required: set[str]
) -> Mapping[str, Any]:
    if not isinstance(raw, Mapping):
        raise HousingError(file, key, f"expected a mapping, got {type(raw).__name__}")
    prefix = "" if key == "<root>" else f"{key}."
    for k in raw:
        if k not in allowed:
            known = ", ".join(sorted(allowed))
            raise HousingError(file, f"{prefix}{k}", f"unknown key (allowed: {known})")
    for k in sorted(required):
        if k not in raw:
            raise HousingError(file, f"{prefix}{k}", "required key is missing")
    return raw


def _text(raw: object, file: str, key: str, allow_empty: bool = False) -> str:
    if not isinstance(raw, str) or (not allow_empty and not raw.strip()):
        raise HousingError(file, key, f"expected a non-empty string, got {raw!r}")
    return raw


def _names(raw: object, file: str, key: str) -> tuple[str, ...]:
    if not isinstance(raw, list) or not raw:
        raise HousingError(file, key, f"expected a non-empty list of names, got {raw!r}")
    names = tuple(_text(v, file, f"{key}[{j}]") for j, v in enumerate(raw))
    for j, n in enumerate(names):
        if n in names[:j]:
            raise HousingError(file, f"{key}[{j}]", f"duplicate name {n!r}")
    return names


def _number(raw: object, file: str, key: str) -> float:
    if isinstance(raw, bool) or not isinstance(raw, (int, float)) or not math.isfinite(raw):
        raise HousingError(file, key, f"expected a finite number, got {raw!r}")
    return float(raw)


def _mode(raw: object, file: str, key: str) -> HousingMode:
    m = _mapping(raw, file, key, _MODE_KEYS, required=_MODE_KEYS)
    fr = _number(m["natural_frequency_hz"], file, f"{key}.natural_frequency_hz")
    zeta = _number(m["damping_ratio"], file, f"{key}.damping_ratio")
    a = _number(m["modal_constant_m_s2_n"], file, f"{key}.modal_constant_m_s2_n")
    if fr <= 0.0:
        raise HousingError(file, f"{key}.natural_frequency_hz", f"must be > 0 Hz, got {fr!r}")
    if not 0.0 < zeta < 1.0:
        raise HousingError(file, f"{key}.damping_ratio", f"must be in (0, 1), got {zeta!r}")
    return HousingMode(fr, zeta, a)


# ----------------------------------------------------------------------------------------------
# Impulse responses (000 eq. 5)
# ----------------------------------------------------------------------------------------------


def _check_band(frf_set: FrfSet, sample_period_s: float, taps: int) -> None:
    """Every mode below Nyquist and decayed within the causal window, else HousingError."""
    nyquist_hz = 0.5 / sample_period_s
    t_taper_s = (taps - taps // TAPER_FRACTION) * sample_period_s
    for row in frf_set.paths:
        for p in row:
            for r, m in enumerate(p.modes):
                key = f"{p.key}.modes[{r}]" if p.key else f"{p.input}->{p.output}.modes[{r}]"
                upper_hz = m.natural_frequency_hz * (1.0 + m.damping_ratio)
                if upper_hz >= nyquist_hz:
                    raise HousingError(
                        frf_set.file,
                        f"{key}.natural_frequency_hz",
                        f"mode at {m.natural_frequency_hz:g} Hz (upper half-power {upper_hz:g} Hz) "
                        f"is not below the Nyquist frequency {nyquist_hz:g} Hz of sample period "
                        f"{sample_period_s:g} s; raise the housing output rate",
                    )
                sigma = m.damping_ratio * 2.0 * np.pi * m.natural_frequency_hz
                if math.exp(-sigma * t_taper_s) > DECAY_LIMIT:
                    decay_samples = -math.log(DECAY_LIMIT) / sigma / sample_period_s
                    need = math.ceil(decay_samples * TAPER_FRACTION / (TAPER_FRACTION - 1))
                    raise HousingError(
                        frf_set.file,
                        key,
                        f"mode at {m.natural_frequency_hz:g} Hz, damping {m.damping_ratio:g} does "
                        f"not decay to {DECAY_LIMIT:g} within taps={taps}; use taps >= {need}",
                    )


def impulse_responses(
    frf_set: FrfSet | FrfTable, sample_period_s: float, taps: int = DEFAULT_TAPS
) -> np.ndarray:
    """Causal FIR impulse responses of every path by IFFT of the inertance (000 eq. 5).

    Steps (module docstring): inertance on the rfft grid of ``N = 2 taps`` points, DC bin 0, Nyquist
    bin real, irfft, keep the first ``taps`` samples, half-Hann taper over the last ``taps // 8``,
    fold the dropped non-causal part into ``h[0]`` so the DC gain is exactly 0.

    Args:
        frf_set: the FRF set.
        sample_period_s: output sample period dt (s), > 0.
        taps: FIR length (samples), >= 16.

    Returns:
        ``h`` of shape (taps, n_outputs, n_inputs) in (m/s^2)/N per sample, in the set's order:
        ``a_o[n] = sum_i sum_k h[k, o, i] F_i[n - k]``.

    Raises:
        HousingError: bad ``sample_period_s`` or ``taps``, a mode at or above Nyquist, or a mode
            that does not decay within ``taps``.
    """
    if not isinstance(frf_set, FrfSet):  # a measured FrfTable: model/frf_io.py
        return frf_set.impulse_responses(sample_period_s, taps)
    dt = _check_period(frf_set.file, sample_period_s)
    taps = _check_taps(frf_set.file, taps)
    _check_band(frf_set, dt, taps)
    spectrum = frf_set.inertance(np.fft.rfftfreq(2 * taps, dt))  # (taps + 1, n_out, n_in)
    return causal_fir(spectrum, taps)


def causal_fir(
    spectrum: np.ndarray, taps: int, check: Callable[[np.ndarray], None] | None = None
) -> np.ndarray:
    """Causal FIR of ``taps`` samples from an inertance on the rfft grid of ``N = 2 taps`` points
    (000 eq. 5; ``spectrum`` shape (taps + 1, ...), modified in place): DC bin 0, Nyquist bin real,
    IFFT, keep the first ``taps`` samples, half-Hann taper over the last ``taps // TAPER_FRACTION``,
    fold the rest into ``h[0]`` so the DC gain is exactly 0. ``check(g)`` sees the whole IFFT
    first (e.g. the decay and non-causal checks of a measured table)."""
    spectrum[0] = 0.0  # DC: no acceleration from a static force
    spectrum[-1] = spectrum[-1].real  # Nyquist bin of a real sequence is real
    g = np.fft.irfft(spectrum, 2 * taps, axis=0)
    if check is not None:
        check(g)
    h = g[:taps].copy()
    n_taper = taps // TAPER_FRACTION
    taper = 0.5 * (1.0 + np.cos(np.pi * (np.arange(1, n_taper + 1) / n_taper)))  # 1 -> 0, half Hann
    h[taps - n_taper :] *= taper.reshape((-1,) + (1,) * (h.ndim - 1))
    h[0] -= h.sum(axis=0)  # fold non-causal part and taper residue: DC gain exactly 0
    return h


def _check_period(file: str, sample_period_s: float) -> float:
    if isinstance(sample_period_s, bool) or not isinstance(sample_period_s, (int, float, np.floating)):
        raise HousingError(file, "sample_period_s", f"expected a number, got {sample_period_s!r}")
    dt = float(sample_period_s)
    if not (math.isfinite(dt) and dt > 0.0):
        raise HousingError(file, "sample_period_s", f"must be a finite number > 0 s, got {dt!r}")
    return dt


def _check_taps(file: str, taps: int) -> int:
    if isinstance(taps, bool) or not isinstance(taps, (int, np.integer)) or taps < 16:
        raise HousingError(file, "taps", f"must be an integer >= 16, got {taps!r}")
    return int(taps)


AXES = ("x", "y", "z")
"""Housing-frame axes of a bearing force input name ``<bearing>_<axis>`` (BearingForces.msg order)."""


def force_input_names(mesh_names: Sequence[str], bearing_names: Sequence[str] = ()) -> tuple[str, ...]:
    """Names of the force columns an FRF set may read: the gear meshes (line-of-action force,
    ``mesh_force_n``), then each bearing's housing-frame components ``<bearing>_x``, ``_y``, ``_z``
    (``/driveline/bearing_forces``, 000 eq. 2-3). :func:`force_columns` stacks the arrays in this order."""
    return tuple(mesh_names) + tuple(f"{b}_{a}" for b in bearing_names for a in AXES)


def force_columns(mesh_force_n: np.ndarray, bearing_force_n: np.ndarray | None = None) -> np.ndarray:
    """(samples, n_mesh + 3 n_bearing) force array in :func:`force_input_names` order.

    Args:
        mesh_force_n: (samples, n_mesh) line-of-action mesh forces (N).
        bearing_force_n: (samples, n_bearing, 3) bearing forces on the housing (N), or None for a
            model without geometry (no bearing columns).
    """
    mesh = np.asarray(mesh_force_n, dtype=float)
    if bearing_force_n is None:
        return mesh
    b = np.asarray(bearing_force_n, dtype=float)
    return np.hstack([mesh, b.reshape(b.shape[0], -1)])


def _input_columns(frf_set: FrfSet | FrfTable, input_names: Sequence[str]) -> np.ndarray:
    """Column of each FRF input in the force array; an FRF input the model lacks is an error."""
    names = tuple(input_names)
    for j, n in enumerate(names):
        if n in names[:j]:
            raise HousingError(frf_set.file, "input_names", f"duplicate force input name {n!r}")
    bearings = sorted({n[:-2] for n in names if n[-2:] in ("_x", "_y", "_z")})
    cols = []
    for j, n in enumerate(frf_set.inputs):
        if n not in names:
            if n[-2:] in ("_x", "_y", "_z"):
                what = (f"bearing {n[:-2]!r} (component {n[-1]}) is not a bearing of the model "
                        f"(bearings: {', '.join(bearings) or 'none: the model has no geometry'})")
            else:
                meshes = [m for m in names if m[-2:] not in ("_x", "_y", "_z")]
                what = (f"input {n!r} is neither a gear mesh nor a bearing component <bearing>_x|y|z of the "
                        f"model (meshes: {', '.join(meshes) or 'none'}; bearings: {', '.join(bearings) or 'none'})")
            raise HousingError(frf_set.file, f"inputs[{j}]", what)
        cols.append(names.index(n))
    return np.asarray(cols, dtype=np.intp)


# ----------------------------------------------------------------------------------------------
# Convolution (000 eq. 4 and 6)
# ----------------------------------------------------------------------------------------------


class HousingEstimator:
    """Streaming MISO housing-acceleration estimator: force batches in, acceleration batches out.

    Input: ``forces`` (samples, len(input_names)) in N, columns in ``input_names`` order (the
    names of :func:`force_input_names`: the model's meshes, then ``<bearing>_x/_y/_z``). Columns
    that are not FRF inputs are ignored. Output: acceleration (samples, len(frf_set.outputs)) in m/s^2.

    The convolution (000 eq. 4 and 6) is :class:`~transmission_sim.model.convolution.PartitionedConvolver`
    (non-uniformly partitioned overlap-save with a direct head): batches of any size, zero history
    after construction or :meth:`reset`, and streaming over batches of any sizes gives the numbers
    of :func:`housing_acceleration` on the concatenated record (relative ~1e-15). Cost for 48 inputs
    x 3 outputs, 8,192 taps, 20 samples per call: ~0.16 ms (``make bench``, ``housing``).
    """

    def __init__(
        self,
        frf_set: FrfSet | FrfTable,
        input_names: Sequence[str],
        sample_period_s: float,
        taps: int = DEFAULT_TAPS,
        block_samples: int = 20,
    ) -> None:
        """Compute the impulse responses and the partitioned kernel spectra.

        Args:
            frf_set: validated FRF set (modal or tabulated).
            input_names: names of the force columns (:func:`force_input_names`).
            sample_period_s: period of the force samples (s), = the acceleration sample period.
            taps: impulse-response length (samples).
            block_samples: the usual batch length (samples per exchange step); sets the first
                partition. Any batch length works.

        Raises:
            HousingError: an FRF input is not in ``input_names`` (names the file and the input),
                a mode the sample rate cannot represent, or bad ``taps``/``sample_period_s``.
        """
        self.frf_set = frf_set
        self.input_names: tuple[str, ...] = tuple(input_names)
        self.output_names: tuple[str, ...] = frf_set.outputs
        self._cols = _input_columns(frf_set, self.input_names)
        self.sample_period_s = float(sample_period_s)
        self.impulse_response = impulse_responses(frf_set, sample_period_s, taps)  # (taps, n_out, n_in)
        self.taps = self.impulse_response.shape[0]
        if int(block_samples) < 1:
            raise HousingError(frf_set.file, "block_samples", f"must be >= 1, got {block_samples}")
        self._conv = PartitionedConvolver(self.impulse_response, first_block=int(block_samples))
        self._selected = np.zeros((0, len(self._cols)))

    @property
    def used_inputs(self) -> tuple[str, ...]:
        """The names of ``input_names`` the FRF set reads, in FRF input order."""
        return tuple(self.input_names[c] for c in self._cols)

    def reset(self) -> None:
        """Forget the force history (as after construction)."""
        self._conv.reset()

    def process(self, forces: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
        """Housing acceleration for the next batch of force samples.

        Args:
            forces: (samples, len(input_names)) forces (N), finite.
            out: optional C-contiguous float64 array (samples, n_outputs) to write into.

        Returns:
            (samples, n_outputs) acceleration (m/s^2) at the same sample instants.

        Raises:
            HousingError: wrong shape or non-finite forces (the history is left unchanged).
        """
        f = np.asarray(forces, dtype=float)
        if f.ndim != 2 or f.shape[1] != len(self.input_names):
            expected = f"(samples, {len(self.input_names)})"
            raise HousingError(self.frf_set.file, "forces", f"expected shape {expected}, got {f.shape}")
        n = f.shape[0]
        if self._selected.shape[0] < n:
            self._selected = np.empty((max(n, 2 * self._selected.shape[0]), len(self._cols)))
        sel = self._selected[:n]
        np.take(f, self._cols, axis=1, out=sel)
        if not np.isfinite(sel).all():
            bad = self.used_inputs[int(np.nonzero(~np.isfinite(sel).all(axis=0))[0][0])]
            raise HousingError(self.frf_set.file, "forces", f"non-finite force on input {bad!r}")
        if out is None:
            out = np.empty((n, len(self.output_names)))
        elif out.shape != (expected := (n, len(self.output_names))) or out.dtype != np.float64 or not (
            out.flags.c_contiguous
        ):
            raise HousingError(self.frf_set.file, "out", f"expected a C-contiguous float64 array {expected}")
        return self._conv.process(sel, out)


def housing_acceleration(
    forces_full: np.ndarray,
    frf_set: FrfSet,
    input_names: Sequence[str],
    sample_period_s: float,
    taps: int = DEFAULT_TAPS,
) -> np.ndarray:
    """Offline housing acceleration of a whole force record (FFT convolution, zero initial history).

    Gives the numbers of :class:`HousingEstimator` fed the same record in any batches (to round-off).

    Args:
        forces_full: (samples, len(input_names)) mesh forces (N).
        frf_set, input_names, sample_period_s, taps: as for :class:`HousingEstimator`.

    Returns:
        (samples, len(frf_set.outputs)) acceleration (m/s^2).
    """
    cols = _input_columns(frf_set, input_names)
    f = np.asarray(forces_full, dtype=float)
    if f.ndim != 2 or f.shape[1] != len(tuple(input_names)):
        expected = f"(samples, {len(tuple(input_names))})"
        raise HousingError(frf_set.file, "forces_full", f"expected shape {expected}, got {f.shape}")
    if not np.isfinite(f).all():
        raise HousingError(frf_set.file, "forces_full", "non-finite mesh force")
    h = impulse_responses(frf_set, sample_period_s, taps)
    n = f.shape[0]
    if n == 0:
        return np.zeros((0, len(frf_set.outputs)))
    n_fft = _fast_length(n + h.shape[0] - 1)
    fu = np.fft.rfft(f[:, cols], n_fft, axis=0)  # (nf, n_in)
    fh = np.fft.rfft(h, n_fft, axis=0)  # (nf, n_out, n_in)
    return np.fft.irfft(np.einsum("foi,fi->fo", fh, fu), n_fft, axis=0)[:n]


def _fast_length(n: int) -> int:
    """Smallest 2^a 3^b 5^c >= n (fast pocketfft sizes)."""
    best = 1 << (n - 1).bit_length()
    p5 = 1
    while p5 < best:
        p35 = p5
        while p35 < best:
            m = p35
            while m < n:
                m *= 2
            best = min(best, m)
            p35 *= 3
        p5 *= 5
    return best
