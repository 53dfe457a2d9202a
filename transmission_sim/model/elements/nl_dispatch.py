"""Kernel dispatch of the speed/angle couplings ("nl" slot, docs/shifting_elements.md).

``nl_torque(kind, d, wa, wb, p, u) -> (T, loss_w)`` calls the torque law of the element type
whose ``KERNEL_ID`` is ``kind``: ``d = theta_a - theta_b`` (rad), ``wa``, ``wb`` (rad/s), ``p`` the
element's ``kernel_row()`` (float64), ``u`` the step's actuator inputs. ``T`` is transmitted from
body_a to body_b (tau_a = -T, tau_b = +T). One ``if`` branch per registered element type; an
unregistered id returns NaN so that a wiring mistake cannot pass silently.
"""

from __future__ import annotations

import math

from numba import njit

from .dual_mass_flywheel import dual_mass_flywheel_torque
from .engine_map import engine_map_torque
from .friction_damper import friction_damper_torque
from .idle_gear_drag import idle_gear_drag_torque
from .speed_controller import speed_controller_torque
from .vehicle import road_load_torque, tyre_torque
from .wet_clutch_drag import wet_clutch_drag_torque

__all__ = ["nl_torque"]


@njit(cache=True, _nrt=False)
def nl_torque(kind, d, wa, wb, p, u):
    if kind == 6:  # engine_map
        return engine_map_torque(d, wa, wb, p, u)
    elif kind == 1:  # dual_mass_flywheel
        return dual_mass_flywheel_torque(d, wa, wb, p, u)
    elif kind == 2:  # wet_clutch_drag
        return wet_clutch_drag_torque(d, wa, wb, p, u)
    elif kind == 3:  # idle_gear_drag
        return idle_gear_drag_torque(d, wa, wb, p, u)
    elif kind == 7:  # speed_controller
        return speed_controller_torque(d, wa, wb, p, u)
    elif kind == 4:  # tyre
        return tyre_torque(d, wa, wb, p, u)
    elif kind == 5:  # road_load
        return road_load_torque(d, wa, wb, p, u)
    elif kind == 8:  # friction_damper
        return friction_damper_torque(d, wa, wb, p, u)
    return math.nan, math.nan
