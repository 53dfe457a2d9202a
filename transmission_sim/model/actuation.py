"""TCU command -> actuator vector ``u`` of one exchange step (held for the step).

Layout (``codes.U_*``, docs/shifting_elements.md)::

    u[0] throttle (-)            u[1] brake pressure (Pa)      u[2] engine torque request (N m, NaN = unused)
    u[3 + i]                     capacity of commanded friction clutch i (N m), ``cm.clutch_inputs`` order
    u[3 + n_clutch + s]          position of sleeve s (m), ``cm.sleeve_names`` order

A clutch or sleeve that a command does not name keeps its previous value (initially the model's
``initial_capacity_nm`` / ``initial_position_m``). A bad command (unknown or repeated name, NaN or
negative capacity, sleeve position outside the fork travel, NaN throttle or pressure) raises
:class:`~transmission_sim.model.errors.ModelError` naming the field and the step and leaves the
held vector unchanged, so the caller can reject that one command and go on.
"""

from __future__ import annotations

import math

import numpy as np

from .codes import U_BRAKE, U_FIRST_CLUTCH, U_THROTTLE, U_TORQUE_REQUEST
from .compile import CompiledModel
from .errors import ModelError
from .signals import TcuInput

__all__ = ["Actuation"]

_WHERE = "TcuCommand"


class Actuation:
    """The held actuator vector of one simulator."""

    def __init__(self, cm: CompiledModel) -> None:
        self.cm = cm
        self.u = np.zeros(cm.n_inputs)
        self.u[U_TORQUE_REQUEST] = math.nan
        for i, name in enumerate(cm.clutch_inputs):  # friction clutches commanded as "clutch"
            self.u[U_FIRST_CLUTCH + i] = cm.model.coupling(name).initial_capacity_nm  # type: ignore[union-attr]
        self._sleeve0 = U_FIRST_CLUTCH + len(cm.clutch_inputs)
        self.u[self._sleeve0 : self._sleeve0 + len(cm.sleeve_names)] = cm.sleeve_initial_m

    def reset(self) -> None:
        self.__init__(self.cm)  # type: ignore[misc]

    def update(self, tcu: TcuInput | None, step: int) -> np.ndarray:
        """Validate ``tcu`` and return the new held vector (a copy is kept; ModelError on bad input)."""
        if tcu is None:
            return self.u
        u = self.u.copy()
        where = f"step {step}"

        def bad(field: str, what: str) -> ModelError:
            return ModelError(_WHERE, f"{where}: {field}", what)

        for field, value, lo, hi in (("throttle", tcu.throttle, 0.0, 1.0), ("brake_pressure_pa", tcu.brake_pressure_pa, 0.0, math.inf)):
            if not math.isfinite(value) or not lo <= value <= hi:
                raise bad(field, f"must be finite and within [{lo:g}, {hi:g}], got {value!r}")
        u[U_THROTTLE] = tcu.throttle
        u[U_BRAKE] = tcu.brake_pressure_pa
        u[U_TORQUE_REQUEST] = tcu.engine_torque_request_nm
        seen: set[str] = set()
        for i, (name, cap) in enumerate(zip(tcu.clutch_names, tcu.clutch_capacity_nm)):
            field = f"clutch_capacity_nm[{i}] ({name})"
            if name not in self.cm.clutch_inputs:
                known = ", ".join(self.cm.clutch_inputs) or "none"
                raise bad(f"clutch_names[{i}]", f"unknown clutch {name!r} (commanded clutches: {known})")
            if name in seen:
                raise bad(f"clutch_names[{i}]", f"clutch {name!r} named twice")
            seen.add(name)
            if not math.isfinite(cap) or cap < 0.0:
                raise bad(field, f"capacity must be finite and >= 0 N m, got {cap!r}")
            u[U_FIRST_CLUTCH + self.cm.clutch_inputs.index(name)] = cap
        seen.clear()
        for i, (name, x) in enumerate(zip(tcu.sleeve_names, tcu.sleeve_position_m)):
            field = f"sleeve_position_m[{i}] ({name})"
            if name not in self.cm.sleeve_names:
                known = ", ".join(self.cm.sleeve_names) or "none"
                raise bad(f"sleeve_names[{i}]", f"unknown sleeve {name!r} (sleeves: {known})")
            if name in seen:
                raise bad(f"sleeve_names[{i}]", f"sleeve {name!r} named twice (engaged both ways)")
            seen.add(name)
            s = self.cm.sleeve_names.index(name)
            travel = float(self.cm.sleeve_travel_m[s])
            if not math.isfinite(x) or abs(x) > travel * (1.0 + 1e-9):
                raise bad(field, f"position must be within the fork travel +-{travel:g} m, got {x!r}")
            u[self._sleeve0 + s] = x
        self.u = u
        return u
