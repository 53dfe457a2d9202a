"""Firing torque: the alternating engine torque of 004 eq. 21, amplitudes by speed and load.

004 eq. 21 writes the engine torque as ``T_E = T_m + sum_{j=1}^{24} T_pj sin(j Omega_p t + phi_j)``
with the firing frequency ``Omega_p``; the paper gives neither the amplitudes nor how they move
with speed and load. This element is the alternating part on the crank (``body_a``) against the
housing (``body_b`` = ground), evaluated on the crank angle ``theta = theta_a - theta_b`` so that
the firing frequency follows the engine speed through a run-up. With ``z`` firings per crank
revolution (a four-stroke engine of N cylinders: z = N/2; V6: 3) and the stated amplitude law::

    T_p1(omega, x) = A_0 + A_x * x + A_w * omega**2      (N m; x = throttle u[0], clamped to [0, 1])
    T_pj = T_p1 * j**(-q)                                 (j = 1 .. n, n <= 24)
    T_E,p = sum_j T_pj * sin(j * z * theta + phi_j)       (004 eq. 21, Omega_p t = z theta)

``A_0 + A_x x`` is the gas-pressure part (a diesel's torque, and with it the cylinder-pressure
harmonic, grows about linearly with the fuel quantity, here the throttle), ``A_w omega**2`` the
reciprocating-inertia part (N m s^2/rad^2 times (rad/s)^2). ``q = 1`` gives 004's baseline
``T_pj = T_p1 / j`` used by the fixed-amplitude scenarios. ``phi_j`` default pi/2 (cosine): a
run from rest angle 0 then starts without a kick of the flywheel speed (docs/seed_004_fit.md).

Sign: the engine drives ``body_a``: ``tau_a = +T_E,p``, i.e. the nl-slot torque ``T = -T_E,p``.
Reported "loss" power ``T * omega`` (W): its mean over a cycle is about zero (an alternating
torque does no net work on a steadily turning crank).

The element has no mean torque and no stiffness: the static equilibrium and the modes leave it
out (like the harmonics of the scenario's ``engine:`` section). Evaluated with one sin/cos of
``z theta`` and the recurrence ``e^{i(j+1)z theta} = e^{ijz theta} e^{iz theta}`` (no per-harmonic
trigonometric call in the substep).

YAML keys: ``name``, ``body_a``, ``body_b`` (default ground), ``firings_per_revolution`` (z > 0),
``harmonics`` (n, 1..24), ``amplitude_nm`` (A_0), ``amplitude_per_throttle_nm`` (A_x, default 0),
``amplitude_per_speed2_nm_s2`` (A_w, default 0), ``decay_exponent`` (q, default 1),
``phase_rad`` (one phase for every harmonic, default pi/2) or ``phases_rad`` (a list of n).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np
from numba import njit

from ..fields import Fields
from .base import GROUND, LinearTerm, NlElement, body_or_ground, body_ref

__all__ = ["MAX_HARMONICS", "FiringTorque", "firing_torque"]

MAX_HARMONICS = 24
"""004 eq. 21 sums 24 harmonics of the firing frequency."""

_HEAD = 5  # (z, n, A_0, A_x, A_w) before the 2n weights


@dataclass(frozen=True)
class FiringTorque(NlElement):
    """Alternating engine torque on ``body_a`` (crank) against ``body_b`` (housing)."""

    TYPE: ClassVar[str] = "firing_torque"
    KERNEL_ID: ClassVar[int] = 10
    FIXED_RATIO: ClassVar[bool] = True  # a torque to ground: no ratio constraint, static balance allowed

    name: str
    body_a: str
    firings_per_revolution: float
    harmonics: int
    amplitude_nm: float
    amplitude_per_throttle_nm: float = 0.0
    amplitude_per_speed2_nm_s2: float = 0.0
    decay_exponent: float = 1.0
    phase_rad: tuple[float, ...] = ()
    body_b: str = GROUND

    @classmethod
    def from_fields(cls, f: Fields, bodies: Sequence[str]) -> FiringTorque:
        name = f.string("name")
        body_a = body_ref(f, "body_a", bodies)
        body_b = body_or_ground(f, "body_b", bodies, default=GROUND)
        if body_a == body_b:
            raise f.error("body_b", f"needs two different bodies, got {body_b!r} twice")
        n = f.integer("harmonics", ge=1)
        if n > MAX_HARMONICS:
            raise f.error("harmonics", f"at most {MAX_HARMONICS} harmonics (004 eq. 21), got {n}")
        raw = f.sequence("phases_rad", [])
        phase = f.number("phase_rad", 0.5 * math.pi)
        if raw and "phase_rad" in f.raw:
            raise f.error("phases_rad", "give phase_rad (one phase for every harmonic) or phases_rad (a list), not both")
        if raw and len(raw) != n:
            raise f.error("phases_rad", f"expected one phase per harmonic ({n}), got {len(raw)}")
        for i, v in enumerate(raw):
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                raise f.error(f"phases_rad[{i}]", f"expected a finite angle (rad), got {v!r}")
        phases = [float(v) for v in raw] if raw else [phase] * n
        el = cls(
            name=name,
            body_a=body_a,
            body_b=body_b,
            firings_per_revolution=f.number("firings_per_revolution", gt=0.0),
            harmonics=n,
            amplitude_nm=f.number("amplitude_nm"),
            amplitude_per_throttle_nm=f.number("amplitude_per_throttle_nm", 0.0),
            amplitude_per_speed2_nm_s2=f.number("amplitude_per_speed2_nm_s2", 0.0),
            decay_exponent=f.number("decay_exponent", 1.0),
            phase_rad=tuple(phases),
        )
        f.done()
        return el

    def first_amplitude_nm(self, speed_rad_s: float, throttle: float) -> float:
        """T_p1 (N m) at ``speed_rad_s`` and ``throttle`` (the law in the module docstring)."""
        x = min(max(throttle, 0.0), 1.0)
        return self.amplitude_nm + self.amplitude_per_throttle_nm * x + self.amplitude_per_speed2_nm_s2 * speed_rad_s**2

    def kernel_row(self) -> tuple[float, ...]:
        """(z, n, A_0, A_x, A_w, j^-q cos(phi_j), j^-q sin(phi_j) for j = 1..n) - the ``p`` of
        :func:`firing_torque`."""
        w = [(j + 1) ** (-self.decay_exponent) for j in range(self.harmonics)]
        cos_w = tuple(wj * math.cos(ph) for wj, ph in zip(w, self.phase_rad))
        sin_w = tuple(wj * math.sin(ph) for wj, ph in zip(w, self.phase_rad))
        head = (self.firings_per_revolution, float(self.harmonics), self.amplitude_nm,
                self.amplitude_per_throttle_nm, self.amplitude_per_speed2_nm_s2)
        return (*head, *cos_w, *sin_w)

    def mean_torques(self, speed_rad_s: Mapping[str, float]) -> list[tuple[str, float]]:  # noqa: ARG002
        return []  # alternating only: the initial static balance leaves it out

    def linear_terms(self) -> list[LinearTerm]:
        return []  # an excitation, not a stiffness: the modes leave it out

    def torque_nm(self, crank_angle_rad: float, speed_rad_s: float, throttle: float) -> float:
        """T_E,p (N m) on the crank, plain Python (tests)."""
        p = np.array(self.kernel_row())
        u = np.array([throttle, 0.0, math.nan])
        return -float(firing_torque(crank_angle_rad, speed_rad_s, 0.0, p, u)[0])


@njit(cache=True, _nrt=False)
def firing_torque(d, wa, wb, p, u):
    """(T, loss_w): T = -T_E,p (N m, the engine drives body_a) and T * omega (W).

    p = :meth:`FiringTorque.kernel_row`; d = crank angle (rad), omega = wa - wb, throttle = u[0].
    """
    w = wa - wb
    x = min(max(u[0], 0.0), 1.0)
    n = int(p[1])
    t_p1 = p[2] + p[3] * x + p[4] * w * w  # amplitude law (module docstring)
    c1 = math.cos(p[0] * d)
    s1 = math.sin(p[0] * d)
    cj = c1
    sj = s1
    acc = 0.0
    for j in range(n):
        # sin(j z theta + phi_j) * j^-q = sin(j z theta) (j^-q cos phi_j) + cos(j z theta) (j^-q sin phi_j)
        acc += sj * p[_HEAD + j] + cj * p[_HEAD + n + j]  # 004 eq. 21
        cj, sj = cj * c1 - sj * s1, sj * c1 + cj * s1
    t_e = t_p1 * acc
    return -t_e, -t_e * w


# the compiled law of the element class above (NlElement.LAW)
FiringTorque.LAW = staticmethod(firing_torque)
