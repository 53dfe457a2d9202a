"""Friction clutch or brake with exact stick-slip; transmissible torque from the TCU command.

Between ``body_a`` and ``body_b`` (``body_b: ground`` makes it a brake to the housing). Slip speed
``w = omega_a - omega_b`` (rad/s). Capacity (transmissible torque, N m) in step k::

    C = max(0, u_clutch + kiss_point_offset_nm)                 (command: clutch; 000: +2 N m)
    C = max(0, torque_per_pressure_nm_pa * p_brake)             (command: brake_pressure)

Two modes (Modelica ``Clutch`` / Simscape "locked / slipping", not a tanh approximation):

- slipping (mode s = sign(w) = +-1): ``T = s * C`` (Coulomb friction, 000 dry clutch; 001
  ``T = mu * p * A * n * r_m`` folded into the commanded capacity).
- locked (mode 0): ``w`` stays exactly 0; ``T`` is the constraint torque that keeps the two
  bodies together, found in every right-hand-side evaluation from the other torques by one small
  linear solve over all locked clutches (the inertias of the locked bodies add up, i.e. the
  system is re-partitioned); the clutch stays locked while ``|T| <= C``.

Switches, located inside the substep by ``kernel.py``: slipping -> locked when ``w`` crosses 0
and the torque needed to hold ``|T_lock| <= C``, else the slip reverses; locked -> slipping
(break-away) when ``|T_lock|`` exceeds ``C``, in the direction of ``T_lock``. ``T`` is the torque
transmitted from body_a to body_b: ``tau_a = -T``, ``tau_b = +T``. Loss power ``T * w`` (W, 0 when
locked). Wet-clutch drag of an open clutch is a separate element (``wet_clutch_drag``, 002 eq. 16-21).

Units: capacity and offset (N m), ``torque_per_pressure_nm_pa`` (N m/Pa).
Limits: offset any sign (the capacity is clipped at 0), torque_per_pressure >= 0, initial capacity >= 0.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, ClassVar, Literal

from ..codes import KIND_FRICTION, U_BRAKE
from ..fields import Fields
from .base import Element, GROUND, LinearTerm, Tie, body_or_ground, body_ref, packed, tie_pair

__all__ = ["FC_WIDTH", "FrictionClutch", "pack_friction"]

# packed row (CompiledModel.fc_par columns); a synchronizer's cone row is all zeros (its capacity
# follows the synchronizer phase)
FC_KISS = 0            # kiss-point offset added to the commanded capacity (N m)
FC_PER_PA = 1          # brake: torque per pressure (N m/Pa)
FC_INITIAL = 2         # initial capacity (N m)
FC_WIDTH = 3


def pack_friction(kiss_point_offset_nm: float, torque_per_pressure_nm_pa: float,
                  initial_capacity_nm: float) -> tuple[float, ...]:
    """The kernel row of one friction row (``FC_*`` columns)."""
    return packed(FC_WIDTH, {FC_KISS: kiss_point_offset_nm, FC_PER_PA: torque_per_pressure_nm_pa,
                             FC_INITIAL: initial_capacity_nm})


@dataclass(frozen=True)
class FrictionClutch(Element):
    """Clutch (or brake to ground) whose capacity is commanded per step."""

    TYPE: ClassVar[str] = "friction_clutch"
    FIXED_RATIO: ClassVar[bool] = False  # no static equilibrium under it (initial.py)

    name: str
    body_a: str
    body_b: str
    command: Literal["clutch", "brake_pressure"] = "clutch"
    kiss_point_offset_nm: float = 0.0
    torque_per_pressure_nm_pa: float = 0.0
    initial_capacity_nm: float = 0.0

    def linear_terms(self) -> list[LinearTerm]:
        return []  # no stiffness: a locked clutch is a constraint (rigid_ties), a slipping one transmits its capacity

    def rigid_ties(self) -> list[tuple[tuple[str, float], ...]]:
        """Constraint rows ``sum coef theta = 0`` at the modal operating point: locked if it starts
        with a capacity (``initial_capacity_nm > 0``), open otherwise."""
        if self.initial_capacity_nm <= 0.0:
            return []
        return [tuple((b, c) for b, c in ((self.body_a, 1.0), (self.body_b, -1.0)) if b != GROUND)]


    def declare_inputs(self, rows: Any) -> None:
        if self.command == "clutch":
            rows.add_clutch_input(self.name)

    def compile_into(self, rows: Any) -> tuple[int, int]:
        src = U_BRAKE if self.command == "brake_pressure" else rows.clutch_input(self.name)
        return KIND_FRICTION, rows.add(
            fc_body=(rows.body(self.body_a), rows.body(self.body_b)),
            fc_par=pack_friction(self.kiss_point_offset_nm, self.torque_per_pressure_nm_pa, self.initial_capacity_nm),
            fc_src=src, fc_sync=-1)  # fmt: skip

    def speed_ties(self) -> list[Tie]:
        """Closed at the start if it starts with a capacity."""
        return [tie_pair(self.body_a, self.body_b)] if self.initial_capacity_nm > 0.0 else []

    @classmethod
    def from_fields(cls, f: Fields, bodies: Sequence[str]) -> FrictionClutch:
        command = f.choice("command", ("clutch", "brake_pressure"), "clutch")
        el = cls(
            name=f.string("name"),
            body_a=body_ref(f, "body_a", bodies),
            body_b=body_or_ground(f, "body_b", bodies),
            command=command,  # type: ignore[arg-type]
            kiss_point_offset_nm=f.number("kiss_point_offset_nm", 0.0),
            torque_per_pressure_nm_pa=(
                f.number("torque_per_pressure_nm_pa", ge=0.0) if command == "brake_pressure" else 0.0
            ),
            initial_capacity_nm=f.number("initial_capacity_nm", 0.0, ge=0.0),
        )
        if el.body_a == el.body_b:
            raise f.error("body_b", f"needs two different bodies, got {el.body_b!r} twice")
        f.done()
        return el
