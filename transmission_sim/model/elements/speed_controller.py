"""Speed controller: proportional speed hold of a dynamometer body to ground (002 bench).

002 Section 2.4 drives the transmission from a speed-controlled main motor ("N/T control mode")
that superimposes a 2nd-order speed fluctuation. Modelled as a large dyno inertia on body_a (the
scenario's engine torque puts the fluctuation on it, amplitude ``I_dyno * A`` for an angular
acceleration amplitude A) held at its mean speed by this viscous-to-reference coupling::

    T = c * (omega_a - omega_ref)          tau_a = -T  (body_b = ground: nothing else is loaded)

The hold is slow by design: the speed error of a constant load torque T_L is ``T_L / c`` (use the
engine mean torque as feed-forward to remove it), and the loop's corner frequency is
``c / (2 pi I)`` with I the inertia the dyno sees; keep it far below the excitation order so
that the controller does not damp the fluctuation it is meant to carry.

Reported "loss" is the power the dyno absorbs from the driveline, ``T * omega_a`` (W); it is
negative while the dyno drives (the element is active, not passive, like load_torque).

Units: ``gain_nms_rad`` (N m s/rad), ``reference_speed_rad_s`` (rad/s).
Limits: gain > 0; body_b must be ``ground`` (the default).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import ClassVar

from numba import njit

from ..fields import Fields
from .base import GROUND, NlElement, body_or_ground, body_ref

__all__ = ["SpeedController", "speed_controller_torque"]


@dataclass(frozen=True)
class SpeedController(NlElement):
    """Proportional speed hold of ``body_a`` at ``reference_speed_rad_s`` against the housing."""

    TYPE: ClassVar[str] = "speed_controller"
    KERNEL_ID: ClassVar[int] = 7

    name: str
    body_a: str
    gain_nms_rad: float
    reference_speed_rad_s: float
    body_b: str = GROUND

    @classmethod
    def from_fields(cls, f: Fields, bodies: Sequence[str]) -> SpeedController:
        el = cls(
            name=f.string("name"),
            body_a=body_ref(f, "body_a", bodies),
            body_b=body_or_ground(f, "body_b", bodies, default=GROUND),
            gain_nms_rad=f.number("gain_nms_rad", gt=0.0),
            reference_speed_rad_s=f.number("reference_speed_rad_s"),
        )
        if el.body_b != GROUND:
            raise f.error("body_b", f"a speed controller acts to ground, got {el.body_b!r}")
        f.done()
        return el

    def kernel_row(self) -> tuple[float, ...]:
        """(c, omega_ref) - the ``p`` of :func:`speed_controller_torque`."""
        return (self.gain_nms_rad, self.reference_speed_rad_s)

    def named_speeds_rad_s(self) -> tuple[float, ...]:
        return (abs(self.reference_speed_rad_s),)


@njit(cache=True, _nrt=False)
def speed_controller_torque(d, wa, wb, p, u):  # noqa: ARG001 - d, wb, u unused (uniform nl signature)
    """(T, absorbed_w): dyno torque (N m) taken from body_a and the power it absorbs (W)."""
    t = p[0] * (wa - p[1])  # dyno speed hold
    return t, t * wa


# the compiled law of each element class above (NlElement.LAW)
SpeedController.LAW = staticmethod(speed_controller_torque)
