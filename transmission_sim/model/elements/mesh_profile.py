"""Mesh profile of a spur gear mesh: stiffness from the contact ratio, tip relief as a no-load
transmission error (the 001 profile-modification study, 001 Figures 12-14).

Mesh cycle ``u = teeth_a * theta_a / (2 pi)`` (one base pitch per unit). A tooth pair enters at
path position ``s = 0`` and leaves at ``s = eps`` (transverse contact ratio, ``1 < eps < 2``); at
phase ``u`` (mod 1) the pairs at ``s = u`` and, for ``u < eps - 1``, ``s = u + 1`` are in contact::

    n(u) = 2 (0 <= u < eps - 1),  1 (eps - 1 <= u < 1)        pairs in contact
    k(u) = k_p * n(u),  k_p = k_m / eps                        single-pair stiffness (N/m)

Tip relief, linear, ``C_a`` (m) at each tip over a roll length ``L`` (base pitches) from each end
of the path (the driven tip where a pair enters, the driver tip where it leaves)::

    e_p(s) = C_a (L - s) / L  (s < L),   C_a (s - (eps - L)) / L  (s > eps - L),   else 0

With every engaged pair loaded (delta above the relief), the pairs act in parallel::

    F = sum_p k_p (delta - e_p) = k(u) * (delta - e(u)),   e(u) = sum_p e_p / n(u)

``e(u)`` is the no-load transmission error (m) the gear mesh subtracts from delta (gear_mesh.py).
Both enter the kernel as Fourier series over the mesh phase ``phi = teeth_a * theta_a``, ``terms``
harmonics each, computed here once from 4096 samples of a cycle; the stiffness terms carry Lanczos
sigma factors, which damp the ringing of the rectangular k(u) so that k stays positive. This is
the classical loaded-mesh approximation of a spur pair; a relief so deep that the loaded teeth
lose contact within the relief (``delta < e_p``) is outside it.

Units: ``tip_relief_m`` (m), ``tip_relief_length`` (base pitches, ``0 <= L <= eps / 2``),
``contact_ratio`` (-). Limits: ``1 < eps < 2``, ``C_a >= 0``, ``4 <= terms <= 64``.
"""

from __future__ import annotations

import math

from dataclasses import dataclass

import numpy as np

from ..fields import Fields

__all__ = ["MeshProfile"]

_SAMPLES = 4096  # samples of one mesh cycle for the Fourier terms


@dataclass(frozen=True)
class MeshProfile:
    """Contact ratio and tip relief of one spur mesh (module docstring)."""

    contact_ratio: float
    tip_relief_m: float = 0.0
    tip_relief_length: float = 0.0
    terms: int = 24

    @classmethod
    def from_fields(cls, f: Fields) -> MeshProfile:
        eps = f.number("contact_ratio", gt=1.0, le=2.0)
        if eps == 2.0:
            raise f.error("contact_ratio", "must be < 2 (two pairs at most in contact), got 2")
        p = cls(contact_ratio=eps, tip_relief_m=f.number("tip_relief_m", 0.0, ge=0.0),
                tip_relief_length=f.number("tip_relief_length", 0.0, ge=0.0, le=eps / 2.0),
                terms=f.integer("terms", 24, ge=4))  # fmt: skip
        if p.terms > 64:
            raise f.error("terms", f"must be <= 64, got {p.terms}")
        if p.tip_relief_m > 0.0 and p.tip_relief_length == 0.0:
            raise f.error("tip_relief_length", "a tip relief needs its roll length (base pitches, > 0)")
        f.done()
        return p

    def pairs_in_contact(self, u: np.ndarray) -> np.ndarray:
        """n(u): 2 in the double-contact part of the cycle, else 1 (module docstring)."""
        return np.where(np.mod(u, 1.0) < self.contact_ratio - 1.0, 2.0, 1.0)

    def pair_relief_m(self, s: np.ndarray) -> np.ndarray:
        """e_p(s) (m): the tip relief of one pair at path position ``s`` in [0, eps)."""
        c, length, eps = self.tip_relief_m, self.tip_relief_length, self.contact_ratio
        if c == 0.0:
            return np.zeros_like(s)
        start = np.clip((length - s) / length, 0.0, None)
        end = np.clip((s - (eps - length)) / length, 0.0, None)
        return c * (start + end)

    def stiffness_n_m(self, u: np.ndarray, mean_n_m: float) -> np.ndarray:
        """k(u) = k_p n(u) with k_p = k_m / eps (N/m), exact (not the series)."""
        return mean_n_m / self.contact_ratio * self.pairs_in_contact(u)

    def transmission_error_m(self, u: np.ndarray) -> np.ndarray:
        """e(u) = sum_p e_p / n(u) (m), exact (not the series)."""
        u = np.mod(u, 1.0)
        n = self.pairs_in_contact(u)
        leaving = np.where(n == 2.0, self.pair_relief_m(u + 1.0), 0.0)
        return (self.pair_relief_m(u) + leaving) / n

    def stiffness_terms(self, mean_n_m: float) -> list[tuple[float, float, float]]:
        """(order, amplitude N/m, phase rad) of k(phi) - k_m with Lanczos sigma factors."""
        return _fourier(self.stiffness_n_m(_grid(), mean_n_m), self.terms, lanczos=True)[1]

    def error_terms(self) -> list[tuple[float, float, float]]:
        """(order, amplitude m, phase rad) of e(phi), its mean as the order-0 term; none without relief."""
        if self.tip_relief_m == 0.0:
            return []
        mean, terms = _fourier(self.transmission_error_m(_grid()), self.terms, lanczos=False)
        return [(0.0, mean, 0.0), *terms]


def _grid() -> np.ndarray:
    return np.arange(_SAMPLES) / _SAMPLES


def _fourier(values: np.ndarray, terms: int, lanczos: bool) -> tuple[float, list[tuple[float, float, float]]]:
    """Mean and ``terms`` cosine terms ``A_r cos(r phi - phase_r)`` of one sampled cycle (phi = 2 pi u)."""
    c = np.fft.rfft(values) / values.size
    out = []
    for r in range(1, terms + 1):
        # scalar libm (math), not numpy's ufuncs: numpy computes sin / atan2 / hypot with AVX-512
        # code on a CPU that has it, and its last bit then differs from an AVX2 machine's
        x = math.pi * r / (terms + 1)
        sigma = math.sin(x) / x if lanczos else 1.0  # Lanczos factor sin(x)/x, x = pi r / (N + 1)
        re, im = float(c[r].real), float(c[r].imag)
        amp = 2.0 * math.hypot(re, im) * sigma
        if amp > 0.0:
            out.append((float(r), amp, -math.atan2(im, re)))
    return float(c[0].real), out
