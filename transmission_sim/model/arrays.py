"""The kernel's arguments as named records: what ``kernel.py`` reads, by name, never by position.

numba compiles a ``typing.NamedTuple`` of arrays like a plain tuple (a struct of array
descriptors, no reference counting in the ``_nrt=False`` hot functions), and ``m.mesh_par``
compiles to the same load as ``m[7]`` did. The column layout of each ``*_par`` array is owned by
its element module (``elements/*.py``: the ``*_`` column constants and ``pack()``).

- :class:`ModelArrays` ``m``: the compiled model (read-only), from :meth:`CompiledModel.kernel_args`;
- :class:`CouplingMap` ``cmap``: coupling -> family rows, for the outputs only;
- :class:`Modes` ``md``: the exact-form modes, frozen during an RK4 step (int64);
- :class:`ElementStates` ``fs``: element states held between steps (float64);
- :class:`StepInputs` ``inp``: the step's held inputs;
- :class:`Scratch` ``sc``: work arrays of a step (RK4 stages, the locked-clutch solve, the latest
  element outputs).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

__all__ = ["CouplingMap", "ElementStates", "ModelArrays", "Modes", "Scratch", "StepInputs"]


class ModelArrays(NamedTuple):
    """Flat arrays of one driveline (fields of :class:`~transmission_sim.model.compile.CompiledModel`
    of the same names; row layouts in the module docstring there)."""

    inv_inertia: np.ndarray      # (n,) 1/(kg m^2)
    shaft_body: np.ndarray       # (n_shaft, 2) int64: body_a, body_b
    shaft_par: np.ndarray        # (n_shaft, SHAFT_WIDTH)  elements/shaft.py
    clutch_body: np.ndarray      # (n_cd, 2)
    clutch_par: np.ndarray       # (n_cd, CD_WIDTH)  elements/clutch_damper.py
    clutch_exact: np.ndarray     # (n_cd,) 1 = exact form
    mesh_body: np.ndarray        # (n_mesh, 3): body_a, body_b, third body (-1 none)
    mesh_par: np.ndarray         # (n_mesh, MESH_WIDTH)  elements/gear_mesh.py
    mesh_exact: np.ndarray       # (n_mesh,) 1 = exact contact
    mesh_harm: np.ndarray        # (n_harm, 4) HARM_* columns
    mesh_harm_start: np.ndarray  # (n_mesh + 1,) mesh j owns harmonics [start[j], start[j + 1])
    drag_body: np.ndarray        # (n_drag,)
    drag_par: np.ndarray         # (n_drag,) c (N m s/rad)
    reldrag_body: np.ndarray     # (n_reldrag, 2)
    reldrag_par: np.ndarray      # (n_reldrag,) c (N m s/rad)
    load_body: np.ndarray        # (n_load,)
    load_par: np.ndarray         # (n_load, LOAD_WIDTH)  elements/load_torque.py
    nl_kind: np.ndarray          # (n_nl,) KERNEL_ID of the element type (elements/nl_dispatch.py)
    nl_body: np.ndarray          # (n_nl, 2)
    nl_par: np.ndarray           # (n_nl, NL_WIDTH) the element's kernel_row()
    bl_body: np.ndarray          # (n_bl, 2)
    bl_par: np.ndarray           # (n_bl, BL_WIDTH)  elements/torsional_backlash.py
    bl_exact: np.ndarray         # (n_bl,) 1 = exact contact
    bl_sync: np.ndarray          # (n_bl,) synchronizer of a dog row, -1 for a torsional backlash
    fc_body: np.ndarray          # (n_fc, 2)
    fc_par: np.ndarray           # (n_fc, FC_WIDTH)  elements/friction_clutch.py
    fc_src: np.ndarray           # (n_fc,) index of the capacity in u (U_BRAKE: brake), -1: a cone
    fc_sync: np.ndarray          # (n_fc,) synchronizer of a cone row, -1 otherwise
    sy_int: np.ndarray           # (n_sync, SY_INT_WIDTH)  elements/synchronizer.py
    sy_par: np.ndarray           # (n_sync, SY_WIDTH)
    mesh_oil: np.ndarray         # (n_mesh, OIL_WIDTH)  elements/oil_film.py


class CouplingMap(NamedTuple):
    """Where each coupling's rows are (model order), for :func:`kernel.coupling_outputs` only.

    Kept out of :class:`ModelArrays`: every array more in the record that the hot functions pass
    each other costs speed (3 more arrays: ``dct_upshift_1_to_4`` kernel -40 %, measured)."""

    coupling_kind: np.ndarray    # (n_couplings,) KIND_* (codes.py)
    coupling_local: np.ndarray   # (n_couplings,) row in that kind's arrays
    pl_range: np.ndarray         # (n_planetary, 2) PL_FIRST, PL_COUNT  elements/planetary_set.py


class Modes(NamedTuple):
    """Exact-form modes (int64), updated by the kernel in place."""

    mesh_mode: np.ndarray        # (n_mesh,) contact: +1 drive flank, -1 coast flank, 0 gap
    clutch_stage: np.ndarray     # (n_cd,) clutch-damper stage: +1, -1 beyond +-phi, 0 inside
    clutch_dir: np.ndarray       # (n_cd,) clutch-damper direction: sign of the twist rate
    bl_mode: np.ndarray          # (n_bl,) contact of a backlash / dog row
    fc_mode: np.ndarray          # (n_fc,) friction: FRICTION_LOCKED or +-1 slipping
    sy_phase: np.ndarray         # (n_sync,) SYNC_* phase (codes.py)

    @classmethod
    def zeros(cls, n_mesh: int, n_cd: int, n_bl: int, n_fc: int, n_sync: int) -> Modes:
        return cls(*(np.zeros(k, dtype=np.int64) for k in (n_mesh, n_cd, n_cd, n_bl, n_fc, n_sync)))

    def copy(self) -> Modes:
        return Modes(*(a.copy() for a in self))


class ElementStates(NamedTuple):
    """Element states held between steps (float64), updated by the kernel in place."""

    fc_cap: np.ndarray           # (n_fc,) friction capacity for the step (N m)
    bl_ref: np.ndarray           # (n_bl,) centre of the dog gap of a backlash row (rad)
    sy_tc: np.ndarray            # (n_sync,) time in cone contact (s)

    @classmethod
    def zeros(cls, n_fc: int, n_bl: int, n_sync: int) -> ElementStates:
        return cls(np.zeros(n_fc), np.zeros(n_bl), np.zeros(n_sync))

    def copy(self) -> ElementStates:
        return ElementStates(*(a.copy() for a in self))


class StepInputs(NamedTuple):
    """Inputs held for one exchange step."""

    eng_body: int                # index of the body the engine torque acts on
    eng_mean: float              # mean engine torque T_m (N m)
    eng_order: np.ndarray        # (n_harm,) engine orders (per rad of the crank)
    eng_amp: np.ndarray          # (n_harm,) amplitudes (N m)
    eng_phase: np.ndarray        # (n_harm,) phases (rad)
    u: np.ndarray                # actuator vector (actuation.py, U_* in codes.py)


# rows of Scratch.rk (state-sized work of one RK4 step, kernel._stages_of)
RK_K1 = 0   # f(y) at the step start
RK_K2 = 1
RK_K3 = 2
RK_K4 = 3
RK_YT = 4   # state of the inner stage being evaluated
RK_Y1 = 5   # end state of the trial step
RK_F1 = 6   # f(y1)
RK_ROWS = 7
# rows of Scratch.mf (mesh forces, N) and Scratch.ft (friction torques, N m) of those evaluations
AT_Y = 0    # with k1
AT_Y1 = 1   # with f1
AT_STAGE = 2
# rows of Scratch.nl (speed/angle couplings at the latest evaluation)
NL_T = 0    # transmitted torque (N m)
NL_LOSS = 1  # loss power (W)


class Scratch(NamedTuple):
    """Work arrays of one exchange step: the RK4 stages, the locked friction solve
    (kernel._friction) and the element outputs of the latest right-hand-side evaluation (read by
    kernel.coupling_outputs). Allocated once per Simulator: a step allocates nothing."""

    rk: np.ndarray               # (RK_ROWS, 2 n) RK_* rows
    mf: np.ndarray               # (3, max(n_mesh, 1)) mesh force F (N), AT_* rows
    ft: np.ndarray               # (3, max(n_fc, 1)) friction torque (N m), AT_* rows
    nl: np.ndarray               # (2, max(n_nl, 1)) NL_T, NL_LOSS of each nl row
    ev: np.ndarray               # (3,) int64: EVENT_* kind, row, new mode of the event located
    lk_idx: np.ndarray           # (max(n_fc, 1),) int64 locked rows
    lk_a: np.ndarray             # (max(n_fc, 1)**2,) the matrix A, row-major
    lk_r: np.ndarray             # (max(n_fc, 1),) right-hand side, then lambda

    @classmethod
    def for_model(cls, n_bodies: int, n_mesh: int, n_fc: int, n_nl: int) -> Scratch:
        k = max(n_fc, 1)
        return cls(np.zeros((RK_ROWS, 2 * n_bodies)), np.zeros((3, max(n_mesh, 1))), np.zeros((3, k)),
                   np.zeros((2, max(n_nl, 1))), np.zeros(3, dtype=np.int64),
                   np.zeros(k, dtype=np.int64), np.zeros(k * k), np.zeros(k))  # fmt: skip
