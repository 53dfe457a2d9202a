"""What every element shares: the body-reference check and the smoothing function xi.

Sign convention (docs/internal_api.md, "Sign convention"): every body turns positive when the
engine drives the driveline forward. A two-body coupling sees (angle rad, speed rad/s) of
``body_a`` and ``body_b`` and applies ``tau_a`` / ``tau_b`` (N m); torsional couplings have
``tau_b = -tau_a``. The reported coupling torque is the transmitted torque ``T = -tau_a``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from abc import ABC, abstractmethod
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np
from numba import njit

from ..fields import Fields

__all__ = ["GROUND", "NL_WIDTH", "Element", "LinearTerm", "NlElement", "Tie", "TwistElement", "body_or_ground",
           "body_ref", "invert_monotone", "packed", "tie_pair", "twist_term", "xi"]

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


Tie = tuple[tuple[str, float], ...]  # a kinematic constraint sum(coef * theta_body) = 0, ground left out


def _tie(*pairs: tuple[str, float]) -> Tie:
    return tuple((b, c) for b, c in pairs if b != GROUND)


def tie_pair(body_a: str, body_b: str) -> Tie:
    """theta_a - theta_b = 0 (a torsional element closed, or a clutch locked)."""
    return _tie((body_a, 1.0), (body_b, -1.0))


def invert_monotone(fun: Any, target: float, scale: float) -> float:
    """Root of ``fun(x) = target`` for a monotone increasing ``fun``, bracketed by expansion from
    ``[-scale, scale]`` (static deflections of the nonlinear laws, ``initial.py``)."""
    from scipy.optimize import brentq

    lo, hi = -scale, scale
    for _ in range(200):
        if fun(lo) <= target <= fun(hi):
            break
        lo, hi = 2 * lo, 2 * hi
    else:  # pragma: no cover
        raise ValueError("no bracket")
    return float(brentq(lambda x: fun(x) - target, lo, hi, xtol=1e-18, rtol=1e-14, maxiter=500))


class Element(ABC):
    """What every coupling type provides to the rest of the model (Modelica's "partial model").

    A coupling module subclasses this next to its equation and overrides what applies to it; the
    defaults say "this element has none of that". Every consumer iterates ``model.couplings`` and
    calls these hooks, never ``isinstance``:

    - ``compile_into(rows)`` (``compile.py``): append the element's kernel rows, return
      ``(KIND_*, row)``; ``declare_inputs(rows)`` runs first, for actuator inputs.
    - ``linear_terms()`` (``modal.py``, the stability estimate): stiffness and damping at the
      modal operating point; ``rigid_ties()``: constraints of elements locked at the start.
    - ``ratio_edge()`` (``kinematics.rigid_ratios``): ``(body_a, body_b, omega_b/omega_a)`` of a
      permanent fixed-ratio connection; ``speed_ties()`` (``kinematics.constrained_speeds``): the
      speed constraints closed at the start.
    - ``mean_torques(speed)`` (``initial.py``): external mean torque on bodies at the given speeds;
      ``static_edge()`` / ``static_deflection()``: how a deflection element carries a static load;
      ``FIXED_RATIO = False`` marks elements under which no static equilibrium is solved.
    - ``named_speeds_rad_s()`` (``simulator.speed_limit``, the plausibility bound): speeds the
      element's parameters name (a controller's reference, the top of a map's speed axis).
    """

    TYPE: ClassVar[str]
    FIXED_RATIO: ClassVar[bool] = True

    def declare_inputs(self, rows: Any) -> None:
        """Register actuator inputs (``rows.add_clutch_input`` / ``rows.add_sleeve``); default none."""

    @abstractmethod
    def compile_into(self, rows: Any) -> tuple[int, int]:
        """Append this element's kernel rows to ``rows`` (``compile.Rows``); return ``(KIND_*, row)``."""

    def linear_terms(self) -> list[LinearTerm]:
        return []

    def rigid_ties(self) -> list[Tie]:
        return []

    def ratio_edge(self) -> tuple[str, str, float] | None:
        return None

    def speed_ties(self) -> list[Tie]:
        return []

    def mean_torques(self, speed_rad_s: Mapping[str, float]) -> list[tuple[str, float]]:  # noqa: ARG002
        return []

    def named_speeds_rad_s(self) -> tuple[float, ...]:
        return ()

    def static_edge(self) -> tuple[str, float, str, float] | None:
        """``(body_a, c_a, body_b, c_b)`` of a deflection q = c_a theta_a + c_b theta_b that carries a
        static generalized force F (tau_a = -c_a F, tau_b = -c_b F); None if not a deflection element.
        A type that returns an edge also defines ``static_deflection(cm, row, force, key) -> q``."""
        return None


class TwistElement(Element):
    """An element on the twist ``theta_a - theta_b`` of two bodies that is always closed (shaft,
    clutch damper, torsional backlash): a ratio-1 connection, a speed tie at the start, a static
    deflection edge with q = theta_a - theta_b."""

    body_a: str
    body_b: str

    def ratio_edge(self) -> tuple[str, str, float]:
        return self.body_a, self.body_b, 1.0

    def speed_ties(self) -> list[Tie]:
        return [tie_pair(self.body_a, self.body_b)]

    def static_edge(self) -> tuple[str, float, str, float]:
        return self.body_a, 1.0, self.body_b, -1.0


class NlElement(Element):
    """A speed/angle coupling of the kernel's ``nl`` slot (docs/shifting_elements.md): subclasses
    set ``TYPE``, a unique ``KERNEL_ID``, ``LAW`` (the compiled law ``(d, wa, wb, p, u) -> (T, loss_w)``,
    wrapped in ``staticmethod``), fields ``body_a`` / ``body_b`` (``body_b`` may be ``ground``) and
    ``kernel_row()``; optionally ``RIGID = True`` (starts with both sides at one speed) and
    ``linear_twist_rad()``. Registered by one line in ``elements/__init__.py`` (``NL_TYPES``)."""

    KERNEL_ID: ClassVar[int]
    LAW: ClassVar[Any]
    RIGID: ClassVar[bool] = False
    FIXED_RATIO: ClassVar[bool] = False
    body_a: str
    body_b: str

    @abstractmethod
    def kernel_row(self) -> tuple[float, ...]:
        """The law's parameter row ``p`` (at most ``NL_WIDTH`` floats)."""

    def linear_twist_rad(self) -> float:
        """Twist where ``modes`` linearises the law (default 0)."""
        return 0.0

    def compile_into(self, rows: Any) -> tuple[int, int]:
        from ..codes import KIND_NL

        row = tuple(float(x) for x in self.kernel_row())
        if len(row) > NL_WIDTH:  # pragma: no cover - element modules keep within NL_WIDTH
            raise ValueError(f"{self.TYPE} {self.name!r}: kernel_row() has {len(row)} > {NL_WIDTH} values")  # type: ignore[attr-defined]
        return KIND_NL, rows.add(nl_kind=int(self.KERNEL_ID), nl_body=(rows.body(self.body_a), rows.body(self.body_b)),
                                 nl_par=row + (0.0,) * (NL_WIDTH - len(row)))  # fmt: skip

    def speed_ties(self) -> list[Tie]:
        return [tie_pair(self.body_a, self.body_b)] if self.RIGID else []

    def linear_terms(self) -> list[LinearTerm]:
        """Numerical tangent stiffness and damping of the compiled law at ``linear_twist_rad()``, at
        rest (central differences); a pure speed law (drag, tyre, engine map) has no stiffness."""
        law = type(self).LAW
        row = np.array(self.kernel_row() or (0.0,), dtype=np.float64)
        u = np.zeros(8)
        d0 = float(self.linear_twist_rad())
        h = 1e-7 * max(1.0, abs(d0))
        k = (law(d0 + h, 0.0, 0.0, row, u)[0] - law(d0 - h, 0.0, 0.0, row, u)[0]) / (2 * h)
        hv = 1e-7
        damping = (law(d0, hv, 0.0, row, u)[0] - law(d0, -hv, 0.0, row, u)[0]) / (2 * hv)
        k = float(k) if k > 0.0 else 0.0
        damping = float(damping) if damping > 0.0 else 0.0  # d T / d omega_a at rest (smoothed friction: T_c / v_s)
        if k == 0.0 and damping == 0.0:
            return []
        return [twist_term(self.body_a, self.body_b, k, damping)]
