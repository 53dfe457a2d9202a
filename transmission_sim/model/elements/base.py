"""What every element shares: the body-reference check and the smoothing function xi.

Sign convention (docs/internal_api.md, "Sign convention"): every body turns positive when the
engine drives the driveline forward. A two-body coupling sees (angle rad, speed rad/s) of
``body_a`` and ``body_b`` and applies ``tau_a`` / ``tau_b`` (N m); torsional couplings have
``tau_b = -tau_a``. The reported coupling torque is the transmitted torque ``T = -tau_a``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from numba import njit

from ..fields import Fields

__all__ = ["GROUND", "NL_WIDTH", "LinearTerm", "body_or_ground", "body_ref", "packed", "twist_term", "xi"]

NL_WIDTH = 64  # columns of CompiledModel.nl_par: the longest kernel_row() an nl element may have
GROUND = "ground"  # reserved body name: the housing (angle and speed 0); never declared under bodies:


def body_ref(f: Fields, key: str, bodies: Sequence[str]) -> str:
    """Read key ``key`` of ``f`` as the name of one of ``bodies``."""
    name = f.string(key)
    if name not in bodies:
        raise f.error(key, f"unknown body {name!r} (bodies: {', '.join(bodies)})")
    return name


def body_or_ground(f: Fields, key: str, bodies: Sequence[str], default: str | None = None) -> str:
    """Read key ``key`` as one of ``bodies`` or the reserved name ``ground`` (the housing)."""
    name = f.string(key, default) if default is not None else f.string(key)
    if name != GROUND and name not in bodies:
        raise f.error(key, f"unknown body {name!r} (bodies: {', '.join(bodies)}, or {GROUND!r})")
    return name


@njit(cache=True, _nrt=False)
def xi(x: float, sigma: float) -> float:
    """Smoothed sign function xi(x, sigma) = 2/pi * atan(sigma*x)."""
    return 0.6366197723675814 * math.atan(sigma * x)  # 004 eq. 11b


def packed(width: int, columns: dict[int, float]) -> tuple[float, ...]:
    """One packed kernel row of ``width`` float64 columns, filled by column constant (the element
    module's ``*_`` names): ``packed(SHAFT_WIDTH, {SHAFT_K: k, SHAFT_C: c})``. Every column must
    be given exactly once, so a layout and its pack() cannot drift apart silently."""
    if sorted(columns) != list(range(width)):
        raise ValueError(f"packed row: columns {sorted(columns)} do not cover 0..{width - 1} once each")
    return tuple(float(columns[i]) for i in range(width))


@dataclass(frozen=True)
class LinearTerm:
    """One term of an element's linearisation at the modal operating point (every backlash closed,
    clutch dampers in their first stage, the initial lock state): a generalized deflection
    ``q = sum coef_i * theta_i`` (``coefficients``: body name -> coef, m or 1; ground left out)
    with tangent stiffness ``stiffness`` (N m/rad for coef 1, N/m for a mesh's radii) and viscous
    damping ``damping`` (same units per second). K += stiffness g g^T, C += damping g g^T."""

    coefficients: tuple[tuple[str, float], ...]
    stiffness: float
    damping: float = 0.0


def twist_term(body_a: str, body_b: str, stiffness: float, damping: float = 0.0) -> LinearTerm:
    """The term of a torsional element between ``body_a`` and ``body_b`` (q = theta_a - theta_b)."""
    return LinearTerm(tuple((b, c) for b, c in ((body_a, 1.0), (body_b, -1.0)) if b != GROUND), stiffness, damping)
