"""The stepper: owns time, step index and state, and steps one exchange step at a time.

Order inside :meth:`Simulator.step` (step k, from t_k = k*exchange_step_s to t_{k+1})::

    1. sample inputs      engine harmonics (EngineInput) held for the step; the TCU command is
                          validated into the actuator vector u (actuation.py: clutch capacities,
                          sleeve positions, throttle, brake); a finite engine torque request
                          replaces the engine's mean torque for the step (000: recorded engine
                          torque replayed); synchronizer phases and friction modes are refreshed
    2. integrate          N = exchange_step_s / substep_s fixed RK4 substeps (kernel.advance_fast or advance_full); the
                          engine torque is evaluated at every RK4 stage on the crank angle; exact
                          contact / stage switches are located inside substeps; mesh samples are
                          written at the start of every (N / samples_per_step)-th substep
    3. emit outputs       StepOutput(step=k, time_s=t_{k+1}, end-of-step state, coupling torques and
                          loss powers at the end state, the samples of this step)
    4. advance            k += 1

Time is ``(k + 1) * exchange_step_s`` (computed, not accumulated). Same inputs give bitwise the same
outputs. A failure raises :class:`ModelError` and leaves the simulator at the start of the failed
step: a state that is non-finite, or a body faster than :attr:`Simulator.speed_limit_rad_s` (no
driveline of these papers turns a shaft at 10 times the fastest speed its model names, nor above
20 000 rpm unless it names such a speed). The error names the sim time, the substep, the body and
the coupling whose torque grew first within the failed step (:meth:`Simulator._diagnose` replays
the step one substep at a time from its start).
"""

from __future__ import annotations

import math
import warnings
from typing import Any

import numpy as np

from .arrays import AT_Y, RK_K1, ElementStates, Modes, Scratch, StepInputs
from .codes import FRICTION_LOCKED, KIND_BACKLASH, KIND_CLUTCH, KIND_SYNC, N_EVENT_COUNTS, U_TORQUE_REQUEST
from .compile import CompiledModel
from .elements.clutch_damper import CD_H2, CD_K1, CD_K2, CD_SIGMA_V
from .elements.gear_mesh import HARM_AMPLITUDE, HARM_KIND, HARM_STIFFNESS, MESH_C, MESH_K, MESH_RA, MESH_RB, MESH_RC
from .elements.synchronizer import SY_BACKLASH_ROW
from .elements.torsional_backlash import BL_C, BL_K
from .jit_cache import entry_point
from .modal import linear_terms
from .errors import ModelError
from .actuation import Actuation
from .kernel import coupling_outputs, init_modes, integrator_for
from .signals import EngineInput, InitialState, StepOutput, TcuInput

__all__ = ["Simulator", "speed_limit", "step_counts"]

_WHERE = "Simulator"


def step_counts(exchange_step_s: float, substep_s: float, output_rate_hz: float) -> tuple[int, int]:
    """(substeps_per_step, samples_per_step), both exact integers; ValueError text otherwise."""
    if not (exchange_step_s > 0 and substep_s > 0 and output_rate_hz > 0):
        raise ValueError("exchange_step_s, substep_s and output_rate_hz must be > 0")
    n_sub = round(exchange_step_s / substep_s)
    if n_sub < 1 or abs(n_sub * substep_s - exchange_step_s) > 1e-9 * exchange_step_s:
        raise ValueError(
            f"exchange_step_s = {exchange_step_s:g} is not an integer multiple of substep_s = {substep_s:g}"
        )
    n_smp = round(exchange_step_s * output_rate_hz)
    if n_smp < 1 or abs(n_smp - exchange_step_s * output_rate_hz) > 1e-9 * max(n_smp, 1):
        raise ValueError(
            f"exchange_step_s * output_rate_hz = {exchange_step_s * output_rate_hz:g} must be an integer >= 1"
        )
    if n_sub % n_smp:
        raise ValueError(
            f"substeps per step ({n_sub}) must be divisible by samples per step ({n_smp}); "
            f"choose output_rate_hz so that 1/output_rate_hz is a multiple of substep_s"
        )
    return n_sub, n_smp


class Simulator:
    """Fixed-step integration of a :class:`CompiledModel` in exchange steps.

    Args:
        cm: the compiled model (not modified).
        exchange_step_s: exchange step (s), an integer multiple of ``substep_s``.
        substep_s: RK4 substep (s).
        output_rate_hz: rate of the batched mesh samples (Hz); ``exchange_step_s*output_rate_hz``
            must be an integer that divides the substeps per step.
        engine_body: name of the body the engine torque acts on (its angle is the crank angle).
    """

    def __init__(
        self,
        cm: CompiledModel,
        exchange_step_s: float,
        substep_s: float,
        output_rate_hz: float,
        engine_body: str,
    ) -> None:
        try:
            self.substeps_per_step, self.samples_per_step = step_counts(exchange_step_s, substep_s, output_rate_hz)
        except ValueError as err:
            raise ModelError(_WHERE, "run", str(err)) from err
        self.cm = cm
        self.exchange_step_s = float(exchange_step_s)
        self.substep_s = float(exchange_step_s) / self.substeps_per_step
        self.output_rate_hz = float(output_rate_hz)
        self.sample_period_s = 1.0 / self.output_rate_hz
        self.engine_body = engine_body
        self._engine_index = cm.body_index(engine_body)
        self._args = cm.kernel_args()
        self._cmap = cm.coupling_map()
        n, nm = cm.n_bodies, cm.n_meshes
        ncd, nbl, nfc, nsy = (cm.clutch_body.shape[0], cm.bl_body.shape[0], cm.fc_body.shape[0], cm.sy_int.shape[0])
        self._y = np.zeros(2 * n)
        # modes (kernel.py md): mesh contact, clutch-damper stage and direction, backlash contact,
        # friction mode, synchronizer phase; element states (fs): friction capacity, dog-gap centre,
        # time in cone contact
        self._md = Modes.zeros(nm, ncd, nbl, nfc, nsy)
        self._fs = ElementStates.zeros(nfc, nbl, nsy)
        self._scratch = Scratch.for_model(n, nm, nfc, cm.nl_kind.shape[0])
        self._advance, self._exact = integrator_for(self._args)  # the kernel of this element set
        # their compiled entry points, resolved at the first step (jit_cache.entry_point)
        self._advance_call: Any = None
        self._outputs_call: Any = None
        self.actuation = Actuation(cm)
        # mode switches located so far, by kind: mesh contact, clutch-damper stage, clutch-damper
        # direction, backlash / dog contact, slip reaching zero, break-away; substeps at MAX_EVENTS
        self.event_counts = np.zeros(N_EVENT_COUNTS, dtype=np.int64)
        self._step = 0
        self._check_stability()
        self.speed_limit_rad_s = speed_limit(cm, np.zeros(n))
        """Plausibility bound on every body speed (rad/s), from :func:`speed_limit` at :meth:`reset`."""

    # -- state ---------------------------------------------------------------------------------
    @property
    def step_index(self) -> int:
        """Index k of the next step to run."""
        return self._step

    @property
    def time_s(self) -> float:
        """Sim time at the start of the next step (s)."""
        return self._step * self.exchange_step_s

    @property
    def state(self) -> np.ndarray:
        """Copy of the state [angles (rad), speeds (rad/s)]."""
        return self._y.copy()

    @property
    def synchronizer_phase(self) -> np.ndarray:
        """Phase per synchronizer (model order): 0 neutral, 1 cone, 2 free-fly, 3 dogs engaged."""
        return self._md.sy_phase.copy()

    @property
    def friction_mode(self) -> np.ndarray:
        """Mode per friction row (clutches and brakes, then the synchronizer cones, model order):
        0 locked, +-1 slipping in that direction."""
        return self._md.fc_mode.copy()

    def reset(self, initial: InitialState | None = None, step: int = 0) -> None:
        """Set the state (default: all zero) and the step index."""
        n = self.cm.n_bodies
        if initial is None:
            self._y[:] = 0.0
        else:
            if initial.angle_rad.shape != (n,):
                raise ModelError(_WHERE, "initial", f"expected {n} body angles, got {initial.angle_rad.shape[0]}")
            self._y[:n] = initial.angle_rad
            self._y[n:] = initial.speed_rad_s
        self._step = int(step)
        self.actuation.reset()
        for a in self._md:
            a[:] = 0
        self._md.fc_mode[:] = 1  # friction rows start slipping; the first step's refresh locks those at zero slip
        for a in self._fs:
            a[:] = 0.0
        n = self.cm.n_bodies
        w = self._y[n:]
        for j, (a, b) in enumerate(self.cm.fc_body):
            slip = (w[a] if a >= 0 else 0.0) - (w[b] if b >= 0 else 0.0)
            self._md.fc_mode[j] = FRICTION_LOCKED if slip == 0.0 else (1 if slip > 0 else -1)
        init_modes(self._y, self._md, self._fs, self._args)
        self.speed_limit_rad_s = speed_limit(self.cm, self._y[n:])

    def warm_up(self) -> None:
        """Compile (or load from the numba cache) every kernel by running one step on a copy."""
        saved = (self._y.copy(), self._md.copy(), self._fs.copy(), self._step, self.actuation.u.copy())
        try:
            self.step(EngineInput(0.0, [1.0], [0.0], [0.0]), None)
        except ModelError:
            pass
        self._y[:] = saved[0]
        for a, b in zip(self._md, saved[1]):
            a[:] = b
        for a, b in zip(self._fs, saved[2]):
            a[:] = b
        self._step = saved[3]
        self.actuation.u = saved[4]

    def derivative(self, y: np.ndarray, engine: EngineInput) -> tuple[np.ndarray, np.ndarray]:
        """(dy/dt, mesh forces) at state ``y`` with the held inputs and modes derived from ``y``
        (for checks against reference integrators; does not change the simulator)."""
        y = np.ascontiguousarray(y, dtype=np.float64)
        md = self._md.copy()
        fs = self._fs.copy()
        init_modes(y, md, fs, self._args)
        inp = self._inputs(engine, self.actuation.u)
        sc = self._scratch
        none = np.empty((0, max(self.cm.n_meshes, 1)))
        self._advance(y.copy(), md, fs, 0, self.substep_s, self.exchange_step_s, 1, self._exact, inp, self._args, sc,
                      none, none, none, none, np.zeros_like(self.event_counts))  # fmt: skip
        return sc.rk[RK_K1].copy(), sc.mf[AT_Y][: self.cm.n_meshes].copy()

    def _inputs(self, engine: EngineInput, u: np.ndarray) -> StepInputs:
        """The kernel's inputs of one step: engine harmonics, and the mean torque replaced by a
        finite engine torque request of the command."""
        mean = engine.mean_torque_nm if np.isnan(u[U_TORQUE_REQUEST]) else float(u[U_TORQUE_REQUEST])
        return StepInputs(self._engine_index, float(mean), np.ascontiguousarray(engine.order),
                          np.ascontiguousarray(engine.amplitude_nm), np.ascontiguousarray(engine.phase_rad), u)

    # -- stepping ------------------------------------------------------------------------------
    def step(self, engine: EngineInput, tcu: TcuInput | None = None) -> StepOutput:
        """Integrate one exchange step and return its outputs (see the module docstring).

        ``tcu`` None holds the previous command. A bad command raises ModelError (field and step
        named) before anything changes: the simulator stays at the start of this step.
        """
        cm = self.cm
        nm = cm.n_meshes
        ns = self.samples_per_step
        disp = np.empty((ns, nm))
        vel = np.empty((ns, nm))
        acc = np.empty((ns, nm))
        force = np.empty((ns, nm))
        u_prev = self.actuation.u
        u = self.actuation.update(tcu, self._step)
        y = self._y.copy()
        md = self._md.copy()
        fs = self._fs.copy()
        inp = self._inputs(engine, u)
        args = (y, md, fs, self.substeps_per_step, self.substep_s, self.substeps_per_step * self.substep_s,  # step_s: n h
                self.substeps_per_step // ns, self._exact, inp, self._args, self._scratch, disp, vel, acc, force,
                self.event_counts)  # fmt: skip
        if self._advance_call is None:
            self._advance_call = entry_point(self._advance, args)
        n_events = self._advance_call(*args)
        n = cm.n_bodies
        if not (np.all(np.isfinite(y)) and np.abs(y[n:]).max(initial=0.0) <= self.speed_limit_rad_s):
            self.actuation.u = u_prev
            raise ModelError(_WHERE, f"step {self._step}", self._diagnose(inp))
        ncp = len(cm.coupling_names)
        torque = np.empty(ncp)
        loss = np.empty(ncp)
        args = (y, md, fs, inp, self._args, self._scratch, self._cmap, torque, loss)
        if self._outputs_call is None:
            self._outputs_call = entry_point(coupling_outputs, args)
        self._outputs_call(*args)
        self._y[:] = y
        for a, b in zip(self._md, md):
            a[:] = b
        for a, b in zip(self._fs, fs):
            a[:] = b
        k = self._step
        self._step += 1
        return StepOutput(
            step=k,
            time_s=(k + 1) * self.exchange_step_s,
            angle_rad=y[:n].copy(),
            speed_rad_s=y[n:].copy(),
            coupling_torque_nm=torque,
            coupling_loss_power_w=loss,
            mesh_displacement_m=disp,
            mesh_velocity_m_s=vel,
            mesh_acceleration_m_s2=acc,
            mesh_force_n=force,
            sample_period_s=self.sample_period_s,
            n_events=int(n_events),
        )

    # -- checks --------------------------------------------------------------------------------
    def _diagnose(self, inp: StepInputs) -> str:
        """Why the step from the current (start) state failed: replays it one substep at a time
        (copies; the simulator is not changed) and names the first substep whose state is
        non-finite or too fast, the body, and the coupling whose torque grew first.

        Growth of coupling c at substep i: |T_c(i)| / max(|T_c(start)|, 1e-3 max_c |T_c(start)|),
        the reference floored so that a coupling idle at the start does not win on noise; "first"
        is the first substep where some coupling reaches GROWTH_NAMED times its start (else the
        largest growth at the last finite substep)."""
        cm, n = self.cm, self.cm.n_bodies
        y, md, fs = self._y.copy(), self._md.copy(), self._fs.copy()
        ncp = len(cm.coupling_names)
        torque, loss = np.empty(ncp), np.empty(ncp)
        ev = np.zeros_like(self.event_counts)
        one = np.empty((1, max(cm.n_meshes, 1)))
        h = self.substep_s

        def outputs() -> np.ndarray:
            coupling_outputs(y, md, fs, inp, self._args, self._scratch, self._cmap, torque, loss)
            return np.abs(torque)

        self._advance(y, md, fs, 0, h, self.exchange_step_s, 1, self._exact, inp, self._args, self._scratch,
                      one, one, one, one, ev)  # fmt: skip # evaluates f and the element outputs at the start
        start = outputs()
        ref = np.maximum(start, max(1e-3 * start.max(initial=0.0), 1e-12))
        grew: tuple[float, int, int] | None = None  # (growth, coupling, substep) first at GROWTH_NAMED
        last = (0.0, -1, -1)
        bad_at, why = self.substeps_per_step - 1, "no substep failed when replayed one at a time"
        for i in range(self.substeps_per_step):
            self._advance(y, md, fs, 1, h, self.exchange_step_s if i == 0 else 0.0, 1, self._exact, inp,
                          self._args, self._scratch, one, one, one, one, ev)  # fmt: skip
            w = y[n:]
            if not np.all(np.isfinite(y)):
                bad = [cm.body_names[b] for b in range(n) if not (math.isfinite(y[b]) and math.isfinite(w[b]))]
                bad_at, why = i, f"the state of body {bad[0]!r} became non-finite"
                break
            growth = outputs() / ref
            c = int(np.nanargmax(np.where(np.isfinite(growth), growth, -1.0))) if ncp else -1
            if c >= 0:
                last = (float(growth[c]), c, i)
                if grew is None and growth[c] >= GROWTH_NAMED:
                    grew = last
            b = int(np.argmax(np.abs(w)))
            if abs(w[b]) > self.speed_limit_rad_s:
                bad_at, why = i, (f"body {cm.body_names[b]!r} reached {w[b]:.4g} rad/s, beyond the plausible "
                                  f"{self.speed_limit_rad_s:.4g} rad/s (Simulator.speed_limit_rad_s)")  # fmt: skip
                break
        t_bad = self.time_s + (bad_at + 1) * h
        if grew is not None:
            growth, c, i = grew
            culprit = (f"; the torque that grew first: coupling {cm.coupling_names[c]!r}, {growth:.3g} x its value at "
                       f"the step start by t = {self.time_s + (i + 1) * h:.9g} s")  # fmt: skip
        else:
            culprit = (f"; no coupling torque grew {GROWTH_NAMED:g} x within the step (largest "
                       f"{last[0]:.3g} x{f', coupling {cm.coupling_names[last[1]]!r}' if last[1] >= 0 else ''}): "
                       f"a steady excess rather than a blow-up, check the applied torques (engine mean torque "
                       f"{inp.eng_mean:.4g} N m on {self.engine_body!r})")  # fmt: skip
        return (f"integration failed at t = {t_bad:.9g} s (substep {bad_at + 1} of {self.substeps_per_step}): {why}"
                f"{culprit}; reduce run.substep_s or check that element's parameters")  # fmt: skip

    def _check_stability(self) -> None:
        """Refuse a substep that RK4 cannot integrate, naming the element; warn near the limit.

        The rates are those of each element alone (stiffness sqrt(k/I_eff), damping c/I_eff): the
        packed rows where they exceed the linearisation (time-varying mesh stiffness at its peak and
        mesh damping, stage 2 and smoothed friction of clutch dampers, every dog row, engaged or not)
        and every element's linear terms (``modal.linear_terms``: shafts, drags, loads, nl laws).
        RK4 is stable for rate * substep below about 2.78 (real axis) to 2.83 (imaginary axis)."""
        cm = self.cm
        inv = cm.inv_inertia
        owner = _row_owners(cm)
        rates: list[tuple[float, str]] = []
        for j, (a, b) in enumerate(cm.clutch_body):
            p = cm.clutch_par[j]
            w = inv[a] + inv[b]
            rates += [(np.sqrt(max(p[CD_K1], p[CD_K2]) * w), owner["clutch", j]),
                      (p[CD_H2] * p[CD_SIGMA_V] / np.pi * w * (0 if cm.clutch_exact[j] else 1), owner["clutch", j])]
        for j, (a, b, c3) in enumerate(cm.mesh_body):
            p = cm.mesh_par[j]
            ra, rb, rc = p[MESH_RA], p[MESH_RB], p[MESH_RC]
            harm = cm.mesh_harm[cm.mesh_harm_start[j] : cm.mesh_harm_start[j + 1]]
            kmax = p[MESH_K] + float(np.abs(harm[harm[:, HARM_KIND] == HARM_STIFFNESS, HARM_AMPLITUDE]).sum())
            w = ra * ra * inv[a] + rb * rb * inv[b] + (rc * rc * inv[c3] if c3 >= 0 else 0.0)
            rates += [(np.sqrt(kmax * w), cm.mesh_names[j]), (p[MESH_C] * w, cm.mesh_names[j])]
        for j, (a, b) in enumerate(cm.bl_body):
            k, c = cm.bl_par[j, BL_K], cm.bl_par[j, BL_C]
            w = inv[a] + inv[b]
            rates += [(np.sqrt(k * w), owner["backlash", j]), (c * w, owner["backlash", j])]
        names = cm.body_names
        for name, term in linear_terms(cm.model):  # every element's own linearisation: drags, loads, nl laws too
            w = sum(coef * coef * inv[names.index(body)] for body, coef in term.coefficients)
            rates += [(np.sqrt(term.stiffness * w), name), (term.damping * w, name)]
        rate, name = max(rates, default=(0.0, ""))
        worst = rate * self.substep_s
        if worst > RK4_LIMIT:
            raise ModelError(cm.model.source_path, f"coupling {name!r}",
                             f"rate {rate:.4g} 1/s: run.substep_s = {self.substep_s:g} s gives rate * substep = "
                             f"{worst:.3g} > {RK4_LIMIT}, beyond the RK4 stability limit (the run would blow up); "
                             f"use run.substep_s <= {2.5 / rate:.2g} s")  # fmt: skip
        if worst > 2.5:
            warnings.warn(
                f"substep_s = {self.substep_s:g} s is near the RK4 stability limit of this model (element {name!r}: "
                f"rate * substep = {worst:.3g} > 2.5); expect blow-up",
                RuntimeWarning,
                stacklevel=3,
            )


GROWTH_NAMED = 10.0
"""Torque growth within one failed step (times its value at the step start) at which a coupling is
named as the one that grew first (:meth:`Simulator._diagnose`)."""

SPEED_MARGIN = 10.0
"""Plausible body speeds: up to this many times the fastest speed the model or its start names."""

SPEED_FLOOR_RAD_S = 20000.0 * math.pi / 30.0
"""The plausibility bound is never below 20 000 rpm (2094 rad/s), whatever the start speeds."""


def speed_limit(cm: CompiledModel, speed_rad_s: np.ndarray) -> float:
    """The plausible body speed bound (rad/s): SPEED_MARGIN times the fastest of the start speeds
    ``speed_rad_s`` and the speeds the model's elements name (a speed controller's reference, the
    top of an engine map's speed axis), and at least SPEED_FLOOR_RAD_S."""
    named = [0.0] + [v for element in cm.model.couplings for v in element.named_speeds_rad_s()]
    fastest = max(max(named), float(np.abs(speed_rad_s).max(initial=0.0)))
    return max(SPEED_FLOOR_RAD_S, SPEED_MARGIN * fastest)


RK4_LIMIT = 2.78
"""rate * substep above which classical RK4 diverges on a real decay (2.785; 2.83 on the
imaginary axis): such a substep is refused."""


def _row_owners(cm: CompiledModel) -> dict[tuple[str, int], str]:
    """(family, row) -> coupling name of the clutch-damper and backlash rows (a synchronizer owns
    its dog row)."""
    out: dict[tuple[str, int], str] = {}
    for name, kind, local in zip(cm.coupling_names, cm.coupling_kind, cm.coupling_local):
        if kind == KIND_CLUTCH:
            out["clutch", int(local)] = name
        elif kind == KIND_BACKLASH:
            out["backlash", int(local)] = name
        elif kind == KIND_SYNC:
            out["backlash", int(cm.sy_int[local, SY_BACKLASH_ROW])] = name
    return out
