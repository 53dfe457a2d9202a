"""The stepper: owns time, step index and state, and steps one exchange step at a time.

Order inside :meth:`Simulator.step` (step k, from t_k = k*exchange_step_s to t_{k+1})::

    1. sample inputs      engine harmonics (EngineInput) held for the step; the TCU command is
                          accepted (no actuated element uses it yet)
    2. integrate          N = exchange_step_s / substep_s fixed RK4 substeps (kernel.advance); the
                          engine torque is evaluated at every RK4 stage on the crank angle; exact
                          contact / stage switches are located inside substeps; mesh samples are
                          written at the start of every (N / samples_per_step)-th substep
    3. emit outputs       StepOutput(step=k, time_s=t_{k+1}, end-of-step state, coupling torques and
                          loss powers at the end state, the samples of this step)
    4. advance            k += 1

Time is ``(k + 1) * exchange_step_s`` (computed, not accumulated). Same inputs give bitwise the same
outputs. A failure (non-finite state) raises :class:`ModelError` and leaves the simulator at the
start of the failed step.
"""

from __future__ import annotations

import warnings

import numpy as np

from .compile import CompiledModel
from .errors import ModelError
from .kernel import advance, coupling_outputs, init_modes
from .signals import EngineInput, InitialState, StepOutput, TcuInput

__all__ = ["Simulator", "step_counts"]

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
        n, nm = cm.n_bodies, cm.n_meshes
        self._y = np.zeros(2 * n)
        self._mesh_mode = np.zeros(nm, dtype=np.int64)
        self._clutch_stage = np.zeros(cm.clutch_body.shape[0], dtype=np.int64)
        self._clutch_dir = np.zeros(cm.clutch_body.shape[0], dtype=np.int64)
        self._step = 0
        self._check_stability()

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
        init_modes(self._y, self._mesh_mode, self._clutch_stage, self._clutch_dir, self._args)

    def warm_up(self) -> None:
        """Compile (or load from the numba cache) every kernel by running one step on a copy."""
        saved = (self._y.copy(), self._mesh_mode.copy(), self._clutch_stage.copy(), self._clutch_dir.copy(), self._step)
        try:
            self.step(EngineInput(0.0, [1.0], [0.0], [0.0]), TcuInput())
        except ModelError:
            pass
        self._y[:], self._mesh_mode[:], self._clutch_stage[:], self._clutch_dir[:] = saved[:4]
        self._step = saved[4]

    # -- stepping ------------------------------------------------------------------------------
    def step(self, engine: EngineInput, tcu: TcuInput | None = None) -> StepOutput:  # noqa: ARG002
        """Integrate one exchange step and return its outputs (see the module docstring)."""
        cm = self.cm
        nm = cm.n_meshes
        ns = self.samples_per_step
        disp = np.empty((ns, nm))
        vel = np.empty((ns, nm))
        acc = np.empty((ns, nm))
        force = np.empty((ns, nm))
        y = self._y.copy()
        modes = (self._mesh_mode.copy(), self._clutch_stage.copy(), self._clutch_dir.copy())
        n_events = advance(
            y,
            modes[0],
            modes[1],
            modes[2],
            self.substeps_per_step,
            self.substep_s,
            self.substeps_per_step // ns,
            self._engine_index,
            engine.mean_torque_nm,
            np.ascontiguousarray(engine.order),
            np.ascontiguousarray(engine.amplitude_nm),
            np.ascontiguousarray(engine.phase_rad),
            self._args,
            disp,
            vel,
            acc,
            force,
        )
        if not np.all(np.isfinite(y)):
            raise ModelError(
                _WHERE,
                f"step {self._step}",
                f"state became non-finite (t = {self.time_s:g} s); reduce substep_s or smoothing sigmas",
            )
        ncp = len(cm.coupling_names)
        torque = np.empty(ncp)
        loss = np.empty(ncp)
        coupling_outputs(y, modes[0], modes[1], modes[2], cm.coupling_kind, cm.coupling_local, self._args, torque, loss)
        self._y[:] = y
        self._mesh_mode[:], self._clutch_stage[:], self._clutch_dir[:] = modes
        k = self._step
        self._step += 1
        n = cm.n_bodies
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
    def _check_stability(self) -> None:
        """Warn when a linear rate of the model exceeds the RK4 stability limit at substep_s."""
        cm = self.cm
        inv = cm.inv_inertia
        rates = []
        for j, (a, b) in enumerate(cm.shaft_body):
            k, c = cm.shaft_par[j]
            w = inv[a] + inv[b]
            rates += [np.sqrt(k * w), c * w]
        for j, (a, b) in enumerate(cm.clutch_body):
            k1, k2, _, _, h2, _, sv = cm.clutch_par[j]
            w = inv[a] + inv[b]
            rates += [np.sqrt(max(k1, k2) * w), h2 * sv / np.pi * w * (0 if cm.clutch_exact[j] else 1)]
        for j, (a, b) in enumerate(cm.mesh_body):
            ra, rb, km, c, _, _ = cm.mesh_par[j]
            kmax = km + float(np.abs(cm.mesh_harm[cm.mesh_harm_start[j] : cm.mesh_harm_start[j + 1], 1]).sum())
            w = ra * ra * inv[a] + rb * rb * inv[b]
            rates += [np.sqrt(kmax * w), c * w]
        worst = max(rates, default=0.0) * self.substep_s
        if worst > 2.5:
            warnings.warn(
                f"substep_s = {self.substep_s:g} s is near or beyond the RK4 stability limit of this model "
                f"(max rate * substep = {worst:.3g} > 2.5); expect blow-up",
                RuntimeWarning,
                stacklevel=3,
            )
