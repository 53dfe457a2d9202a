"""Numba kernels: right-hand side, fixed-step RK4 and one exchange step (:func:`advance_fast`,
:func:`advance_full`, :func:`advance_plain`; :func:`integrator_for` picks the one of a model).

Pure functions over the flat arrays of :class:`~transmission_sim.model.compile.CompiledModel`
(passed as the named record ``m = cm.kernel_args()``, ``arrays.ModelArrays``); no mutable globals,
no allocation inside the substep loop. Every array is read by name (``m.mesh_par``), every row
column by its owner's constant (``MESH_K``, ``elements/gear_mesh.py``), every kind, phase and event
by its name in ``codes.py``; each element family's torque and loss come from one law in its module
(``shaft_law``, ``clutch_damper_law``, ``clearance_law`` (meshes, backlash, dogs), ``load_law``,
``viscous_law``, ``nl_torque``), called by the right-hand side and by :func:`coupling_outputs`.

Structure: two bodies of the right-hand side (``_rhs_fast``: shafts, clutch dampers, meshes,
drags, loads, backlash, the seed 003 / 004 element set; ``_rhs_full``: also nl elements, friction
rows, planetary carriers and oil films); classical RK4 written once (:func:`_stages_of`) and
instantiated per body; one exchange step with event location written once (:func:`_advance_of`)
and instantiated per RK4. A driveline compiles only the instance it runs on (cold start of the
default scenario about 19 s on a 2-vCPU AMD EPYC VM, of a DCT one about the same again).

State ``y = [theta_0 .. theta_{n-1}, omega_0 .. omega_{n-1}]`` (rad, rad/s), model body order;
body index -1 is the housing (``ground``: angle and speed 0). Equations of motion:
``I_i * domega_i/dt = sum of element torques on i`` (004 eq. 15-20), with the engine torque on
the engine body evaluated at every RK4 stage against that body's own angle::

    T_E = T_m + sum_j A_j * sin(order_j * theta_engine + phase_j)        (004 eq. 21)

The right-hand side is autonomous within a step (time enters through the angles and the step's
held actuator inputs ``u``), so RK4 needs no time.

Argument records (named tuples, ``arrays.py``, so that the signatures stay short):

- ``m`` the model arrays (:class:`~transmission_sim.model.arrays.ModelArrays`);
- ``md`` int64 modes (:class:`~transmission_sim.model.arrays.Modes`);
- ``fs`` float64 element states (:class:`~transmission_sim.model.arrays.ElementStates`): friction
  capacity (N m) for the step, dog-gap centre (rad) of each backlash row, time in cone contact (s);
- ``inp`` the step's inputs (:class:`~transmission_sim.model.arrays.StepInputs`);
- ``sc`` work arrays of a step (:class:`~transmission_sim.model.arrays.Scratch`): the RK4 stages,
  the locked-clutch solve, the element outputs of the latest evaluation.

Exact forms (meshes with ``contact: exact``, clutch dampers with ``form: exact``, torsional
backlash and dogs, friction clutches): the piecewise state of each such element is a *mode*
frozen during an RK4 step, so every RK4 stage sees one smooth branch. After a trial step the mode
implied by the end state is compared with the frozen mode; on a mismatch the crossing of the
switching function (``|delta| - x_b``, ``|delta_1| - phi``, ``ddelta_1``, the clutch slip speed,
or ``|T_lock| - capacity``) is located on the cubic Hermite interpolant of the trial step (state
and derivative at both ends, earliest crossing first; the break-away torque by the secant), the
step is redone from the start up to that instant in the old mode, the mode is switched, and the
rest of the substep is integrated in the new mode (at most ``MAX_EVENTS`` switches per substep;
beyond that the end state's modes are accepted, which only happens in sticking chatter). Two
crossings inside one trial step (in and out again within one substep) are not detected.

Locked friction clutches (``friction_clutch.py``): with the other torques known, the constraint
torques lambda of all locked clutches solve ``A lambda = -(relative free acceleration)`` (one
small Gaussian elimination per right-hand side), so locked bodies move as one (no creep). On
locking, the two speeds are set to their common, momentum-conserving value.

Numba cache caveat: ``cache=True`` keys the cache on this file only. ``tools/ros_env.sh`` (and so
every make target) points NUMBA_CACHE_DIR at a directory keyed on a hash of all of model/, so an
edit of an element's force law gets a fresh cache; outside it, after editing ``elements/*.py``
delete the cache directory (numba does not track that dependency).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .arrays import AT_STAGE, AT_Y, AT_Y1, NL_LOSS, NL_T, RK_F1, RK_K1, RK_K2, RK_K3, RK_K4, RK_Y1, RK_YT
from .codes import (
    BODY_A,
    BODY_B,
    EVENT_BACKLASH_CONTACT,
    EVENT_BREAK_AWAY,
    EVENT_CLUTCH_DIRECTION,
    EVENT_CLUTCH_STAGE,
    EVENT_MAX_EVENTS,
    EVENT_MESH_CONTACT,
    EVENT_SLIP_ZERO,
    FRICTION_LOCKED,
    KIND_BACKLASH,
    KIND_CLUTCH,
    KIND_DRAG,
    KIND_LOAD,
    KIND_MESH,
    KIND_NL,
    KIND_PLANETARY,
    KIND_RELDRAG,
    KIND_SHAFT,
    KIND_SYNC,
    SYNC_CONE,
    SYNC_ENGAGED,
    SYNC_FREE_FLY,
    SYNC_NEUTRAL,
    U_BRAKE,
)
from .elements.clutch_damper import (
    CD_H1,
    CD_H2,
    CD_K1,
    CD_K2,
    CD_PHI,
    CD_SIGMA,
    CD_SIGMA_V,
    clutch_damper_law,
    clutch_stage_region,
)
from .elements.drag import viscous_law
from .elements.friction_clutch import FC_KISS, FC_PER_PA
from .elements.gear_mesh import (
    MESH_BODY_C,
    MESH_C,
    MESH_DAMP_ALWAYS,
    MESH_K,
    MESH_SIGMA,
    MESH_RA,
    MESH_RB,
    MESH_RC,
    MESH_XB,
    backlash_region,
    clearance_law,
    mesh_error,
    mesh_terms,
)
from .elements.load_torque import LOAD_C, LOAD_TORQUE, load_law
from .elements.nl_dispatch import nl_torque
from .elements.oil_film import OIL_A, OIL_B, OIL_HMIN, OIL_ON, oil_film_force_loss
from .elements.planetary_set import PL_COUNT, PL_FIRST
from .elements.shaft import SHAFT_C, SHAFT_K, shaft_law
from .elements.synchronizer import (
    SY_BACKLASH_ROW,
    SY_CONE_M,
    SY_CONE_TORQUE,
    SY_DOG_M,
    SY_DOG_PITCH,
    SY_FRICTION_ROW,
    SY_GEAR,
    SY_RISE_S,
    SY_SHAFT,
    SY_SIDE,
    SY_U,
)
from .elements.torsional_backlash import BL_C, BL_DAMP_ALWAYS, BL_K, BL_SIGMA, BL_XB
from .jit_cache import own_name

__all__ = ["MAX_EVENTS", "advance_fast", "advance_full", "advance_plain", "coupling_outputs", "init_modes", "integrator_for"]

MAX_EVENTS = 8


@njit(cache=True, inline="always")
def _ang(y, i):
    return y[i] if i >= 0 else 0.0


@njit(cache=True, inline="always")
def _spd(y, n, i):
    return y[n + i] if i >= 0 else 0.0


@njit(cache=True, inline="always")
def _same(i, j):
    return i >= 0 and i == j


@njit(cache=True, inline="always")
def _sign(x):
    return 1 if x > 0.0 else (-1 if x < 0.0 else 0)


@njit(cache=True, inline="always")
def _shaft(shaft_par, j, d, dv):
    """shaft_law of row j (columns by name)."""
    return shaft_law(d, dv, shaft_par[j, SHAFT_K], shaft_par[j, SHAFT_C])


@njit(cache=True, inline="always")
def _clutch(clutch_par, j, d, dv, exact, stage, direction):
    """clutch_damper_law of row j (columns by name)."""
    return clutch_damper_law(d, dv, clutch_par[j, CD_K1], clutch_par[j, CD_K2], clutch_par[j, CD_PHI],
                             clutch_par[j, CD_H1], clutch_par[j, CD_H2], clutch_par[j, CD_SIGMA],
                             clutch_par[j, CD_SIGMA_V], exact, stage, direction)  # fmt: skip


@njit(cache=True, inline="always")
def _backlash(bl_par, j, d, dd, exact, mode):
    """clearance_law of backlash row j (columns by name)."""
    return clearance_law(d, dd, bl_par[j, BL_K], bl_par[j, BL_C], bl_par[j, BL_XB], bl_par[j, BL_SIGMA],
                         bl_par[j, BL_DAMP_ALWAYS], exact, mode)  # 003 eq. 6 in rotation # fmt: skip


@njit(cache=True, inline="always")
def _load(load_par, j, w):
    """load_law of row j (columns by name)."""
    return load_law(w, load_par[j, LOAD_TORQUE], load_par[j, LOAD_C])


@njit(cache=True, inline="always")
def _mesh_lin(y, off, mesh_body, mesh_par, j, full):
    """``r_a x_a - r_b x_b`` of mesh j on ``x = y[off:]`` (off 0: delta (m) from the angles; off n:
    its rate from the speeds, or from the accelerations when ``y`` is a derivative), 004 delta_3..5
    in their own positive directions; with ``full`` also ``+ r_c x_c`` (planetary carrier, + 0 for none)."""
    v = mesh_par[j, MESH_RA] * y[off + mesh_body[j, BODY_A]] - mesh_par[j, MESH_RB] * y[off + mesh_body[j, BODY_B]]
    if full:
        c3 = mesh_body[j, MESH_BODY_C]
        v += mesh_par[j, MESH_RC] * (y[off + c3] if c3 >= 0 else 0.0)
    return v


@njit(cache=True, inline="always")
def _mesh_delta(y, n, mesh_body, mesh_par, j, full):
    """(delta (m), d delta/dt (m/s)) of mesh j at state ``y`` (``_mesh_lin``)."""
    return _mesh_lin(y, 0, mesh_body, mesh_par, j, full), _mesh_lin(y, n, mesh_body, mesh_par, j, full)


@njit(cache=True, inline="always")
def _mesh_gap(y, n, mesh_body, mesh_par, mesh_harm, mesh_harm_start, j, full):
    """(delta - e, its rate) of mesh j at state ``y``: the deflection the backlash law sees, with the
    no-load transmission error e(phi) of a profile taken off (gear_mesh.mesh_error; e = 0 without)."""
    d, dd = _mesh_delta(y, n, mesh_body, mesh_par, j, full)
    i0 = mesh_harm_start[j]
    i1 = mesh_harm_start[j + 1]
    if i1 > i0:
        a = mesh_body[j, BODY_A]
        e, de = mesh_error(y[a], y[n + a], mesh_harm, i0, i1)  # mesh_profile.py: F = k (delta - e)
        d -= e
        dd -= de
    return d, dd


@njit(cache=True, inline="always")
def _mesh_force(y, n, mesh_body, mesh_par, mesh_exact, mesh_harm, mesh_harm_start, mesh_oil, mesh_mode, j, full):
    """(F (N), loss (W)) of mesh j at state ``y``: time-varying stiffness (003 eq. 4), transmission
    error (mesh_profile.py), backlash and damping (``gear_mesh.clearance_law``), with ``full`` the
    oil film (002 eq. 7-9)."""
    d, dd = _mesh_delta(y, n, mesh_body, mesh_par, j, full)
    i0 = mesh_harm_start[j]
    i1 = mesh_harm_start[j + 1]
    k = mesh_par[j, MESH_K]
    if i1 > i0:  # 003 eq. 4 and the profile's no-load error (mesh_profile.py), as _mesh_gap, in one pass
        a = mesh_body[j, BODY_A]
        k, e, de = mesh_terms(y[a], y[n + a], k, mesh_harm, i0, i1)
        d -= e
        dd -= de
    force, loss = clearance_law(d, dd, k, mesh_par[j, MESH_C], mesh_par[j, MESH_XB], mesh_par[j, MESH_SIGMA],
                                mesh_par[j, MESH_DAMP_ALWAYS], mesh_exact[j], mesh_mode[j])  # 004 eq. 13 / 14 # fmt: skip
    if full and mesh_oil[j, OIL_ON] > 0.0:
        f_oil, l_oil = oil_film_force_loss(d, dd, mesh_par[j, MESH_XB], mesh_oil[j, OIL_A], mesh_oil[j, OIL_B],
                                           mesh_oil[j, OIL_HMIN])  # 002 eq. 7-9 # fmt: skip
        force += f_oil
        loss += l_oil
    return force, loss


@njit(cache=True, inline="always")
def _backlash_rel(y, n, bl_body, bl_ref, j):
    """(angle from the gap centre (rad), rate (rad/s)) of backlash row j."""
    a = bl_body[j, BODY_A]
    b = bl_body[j, BODY_B]
    return y[a] - y[b] - bl_ref[j], y[n + a] - y[n + b]


@njit(cache=True, inline="always")
def _backlash_active(bl_sync, sy_phase, j):
    """A torsional backlash always; a synchronizer's dog row only with the dogs engaged."""
    s = bl_sync[j]
    return s < 0 or sy_phase[s] == SYNC_ENGAGED


@njit(cache=True, inline="always")
def _rhs_fast(y, dy, mf, ft, md, fs, inp, m, sc):  # noqa: ARG001 - same signature as _rhs_full
    """dy = f(y) of a driveline without nl elements, friction rows, planetary carriers or oil films
    (the seed 003 / 004 element set); also the mesh forces F (N) into ``mf``.

    One of the two bodies of the right-hand side; each is numba-inlined once, into its own
    :func:`_stages_of` instance (the nl and friction sections in one body cost drivelines that have
    none of them 40-60 % of their speed, measured)."""
    _rhs_terms(y, dy, mf, md, fs, inp, m, False)
    inv_inertia = m.inv_inertia
    n = inv_inertia.shape[0]
    for i in range(n):
        dy[n + i] *= inv_inertia[i]


@njit(cache=True, inline="always")
def _rhs_full(y, dy, mf, ft, md, fs, inp, m, sc):
    """dy = f(y) of any driveline: the common terms, the nl couplings and the friction rows; also
    the mesh forces F (N) into ``mf``, the friction torques (N m, transmitted from body_a) into
    ``ft`` and each nl row's torque and loss into ``sc.nl``."""
    _rhs_terms(y, dy, mf, md, fs, inp, m, True)
    nl_kind, nl_body, nl_par, nl_out = m.nl_kind, m.nl_body, m.nl_par, sc.nl
    u = inp.u
    n = m.inv_inertia.shape[0]
    # speed/angle couplings (elements/nl_dispatch.py)
    for j in range(nl_kind.shape[0]):
        a = nl_body[j, BODY_A]
        b = nl_body[j, BODY_B]
        t, loss = nl_torque(nl_kind[j], _ang(y, a) - _ang(y, b), _spd(y, n, a), _spd(y, n, b), nl_par[j], u)
        nl_out[NL_T, j] = t
        nl_out[NL_LOSS, j] = loss
        if a >= 0:
            dy[n + a] -= t
        if b >= 0:
            dy[n + b] += t
    _friction(dy, ft, m.fc_body, md.fc_mode, fs.fc_cap, m.inv_inertia, sc.lk_idx, sc.lk_a, sc.lk_r)  # + torques -> accelerations


@njit(cache=True, inline="always")
def _rhs_terms(y, dy, mf, md, fs, inp, m, full):
    """Torque sums in ``dy[n:]`` (and dy[:n] = speeds): engine, shafts, clutch dampers, meshes,
    drags, loads, torsional backlash and dogs; with ``full`` (a constant at each call site, so the
    compiler drops the dead code) also the planetary carrier terms and oil films of the meshes.

    The arrays are taken out of the records once, at the top (as locals the compiler keeps them
    in registers across the loops; read through the record inside the loops, the RK4 stages with
    this body inlined ran 1.6x slower, measured)."""
    shaft_body, shaft_par = m.shaft_body, m.shaft_par
    clutch_body, clutch_par, clutch_exact = m.clutch_body, m.clutch_par, m.clutch_exact
    mesh_body, mesh_par, mesh_exact, mesh_harm, mesh_harm_start, mesh_oil = (
        m.mesh_body, m.mesh_par, m.mesh_exact, m.mesh_harm, m.mesh_harm_start, m.mesh_oil)
    drag_body, drag_par, reldrag_body, reldrag_par = m.drag_body, m.drag_par, m.reldrag_body, m.reldrag_par
    load_body, load_par = m.load_body, m.load_par
    bl_body, bl_par, bl_exact, bl_sync = m.bl_body, m.bl_par, m.bl_exact, m.bl_sync
    mesh_mode, clutch_stage, clutch_dir, bl_mode, sy_phase = md.mesh_mode, md.clutch_stage, md.clutch_dir, md.bl_mode, md.sy_phase
    bl_ref = fs.bl_ref
    eng_body, eng_mean, eng_order, eng_amp, eng_phase = inp.eng_body, inp.eng_mean, inp.eng_order, inp.eng_amp, inp.eng_phase
    n = m.inv_inertia.shape[0]
    for i in range(n):
        dy[i] = y[n + i]
        dy[n + i] = 0.0
    # engine torque on the crank angle
    th_e = y[eng_body]
    te = eng_mean
    for j in range(eng_order.shape[0]):
        te += eng_amp[j] * math.sin(eng_order[j] * th_e + eng_phase[j])  # 004 eq. 21
    dy[n + eng_body] += te
    # shafts
    for j in range(shaft_body.shape[0]):
        a = shaft_body[j, BODY_A]
        b = shaft_body[j, BODY_B]
        t, _ = _shaft(shaft_par, j, y[a] - y[b], y[n + a] - y[n + b])
        dy[n + a] -= t  # tau_a = -T
        dy[n + b] += t  # tau_b = +T
    # clutch dampers
    for j in range(clutch_body.shape[0]):
        a = clutch_body[j, BODY_A]
        b = clutch_body[j, BODY_B]
        t, _ = _clutch(clutch_par, j, y[a] - y[b], y[n + a] - y[n + b], clutch_exact[j], clutch_stage[j], clutch_dir[j])
        dy[n + a] -= t  # 004 eq. 15
        dy[n + b] += t  # 004 eq. 16
    # gear meshes (third body: planetary carrier)
    for j in range(mesh_body.shape[0]):
        force, _ = _mesh_force(y, n, mesh_body, mesh_par, mesh_exact, mesh_harm, mesh_harm_start, mesh_oil, mesh_mode,
                               j, full)  # fmt: skip
        mf[j] = force
        a = mesh_body[j, BODY_A]
        b = mesh_body[j, BODY_B]
        dy[n + a] -= mesh_par[j, MESH_RA] * force  # 004 eq. 17: tau_a = -r_a F
        dy[n + b] += mesh_par[j, MESH_RB] * force  # 004 eq. 18: tau_b = +r_b F
        if full:
            c3 = mesh_body[j, MESH_BODY_C]
            if c3 >= 0:
                dy[n + c3] -= mesh_par[j, MESH_RC] * force  # tau_c = -(d delta / d theta_c) F
    # drags to ground
    for j in range(drag_body.shape[0]):
        i = drag_body[j]
        t, _ = viscous_law(y[n + i], drag_par[j])
        dy[n + i] -= t  # 004 eq. 22
    # relative drags
    for j in range(reldrag_body.shape[0]):
        a = reldrag_body[j, BODY_A]
        b = reldrag_body[j, BODY_B]
        t, _ = viscous_law(y[n + a] - y[n + b], reldrag_par[j])  # 004 eq. 23, T_D4 = -t on body_a
        dy[n + a] -= t
        dy[n + b] += t
    # loads
    for j in range(load_body.shape[0]):
        i = load_body[j]
        t, _ = _load(load_par, j, y[n + i])
        dy[n + i] -= t
    # torsional backlash and engaged dog teeth
    for j in range(bl_body.shape[0]):
        if not _backlash_active(bl_sync, sy_phase, j):
            continue
        d, dd = _backlash_rel(y, n, bl_body, bl_ref, j)
        t, _ = _backlash(bl_par, j, d, dd, bl_exact[j], bl_mode[j])  # 003 eq. 1-3, 6
        a = bl_body[j, BODY_A]
        b = bl_body[j, BODY_B]
        dy[n + a] -= t
        dy[n + b] += t


@njit(cache=True, inline="always")
def _friction(dy, ft, fc_body, fc_mode, fc_cap, inv_inertia, lk_idx, lk_a, lk_r):
    """Friction rows of the right-hand side, on the torque sums in ``dy[n:]``: slipping rows add
    +-capacity; locked rows get the constraint torques of one linear solve; then torques ->
    accelerations (also without friction rows)."""
    n = inv_inertia.shape[0]
    # friction clutches, cones and brakes: slipping rows transmit +-capacity
    nlk = 0
    for j in range(fc_body.shape[0]):
        mode = fc_mode[j]
        if mode == FRICTION_LOCKED:
            lk_idx[nlk] = j
            nlk += 1
            continue
        a = fc_body[j, BODY_A]
        b = fc_body[j, BODY_B]
        t = mode * fc_cap[j]  # Coulomb friction at the capacity (friction_clutch.py)
        ft[j] = t
        if a >= 0:
            dy[n + a] -= t
        if b >= 0:
            dy[n + b] += t
    if nlk > 0:
        # locked rows: A lambda = -(free relative acceleration), A[p, q] = d(relacc_p)/d(lambda_q)
        for p in range(nlk):
            jp = lk_idx[p]
            ap = fc_body[jp, BODY_A]
            bp = fc_body[jp, BODY_B]
            acc = 0.0
            ia = 0.0
            ib = 0.0
            if ap >= 0:
                ia = inv_inertia[ap]
                acc += dy[n + ap] * ia
            if bp >= 0:
                ib = inv_inertia[bp]
                acc -= dy[n + bp] * ib
            lk_r[p] = -acc
            for q in range(nlk):
                jq = lk_idx[q]
                aq = fc_body[jq, BODY_A]
                bq = fc_body[jq, BODY_B]
                v = 0.0
                if _same(ap, aq):
                    v -= ia
                if _same(ap, bq):
                    v += ia
                if _same(bp, aq):
                    v += ib
                if _same(bp, bq):
                    v -= ib
                lk_a[p * nlk + q] = v
        # Gaussian elimination with partial pivoting
        for col in range(nlk):
            piv = col
            best = abs(lk_a[col * nlk + col])
            for r in range(col + 1, nlk):
                v = abs(lk_a[r * nlk + col])
                if v > best:
                    best = v
                    piv = r
            if best == 0.0:  # tie-up: two locked paths fix the same relative motion
                for r in range(nlk):
                    lk_r[r] = math.nan
                break
            if piv != col:
                for q in range(nlk):
                    tmp = lk_a[col * nlk + q]
                    lk_a[col * nlk + q] = lk_a[piv * nlk + q]
                    lk_a[piv * nlk + q] = tmp
                tmp = lk_r[col]
                lk_r[col] = lk_r[piv]
                lk_r[piv] = tmp
            dia = lk_a[col * nlk + col]
            for r in range(col + 1, nlk):
                fac = lk_a[r * nlk + col] / dia
                if fac != 0.0:
                    for q in range(col, nlk):
                        lk_a[r * nlk + q] -= fac * lk_a[col * nlk + q]
                    lk_r[r] -= fac * lk_r[col]
        for p in range(nlk - 1, -1, -1):
            v = lk_r[p]
            for q in range(p + 1, nlk):
                v -= lk_a[p * nlk + q] * lk_r[q]
            lk_r[p] = v / lk_a[p * nlk + p]
        for p in range(nlk):
            j = lk_idx[p]
            a = fc_body[j, BODY_A]
            b = fc_body[j, BODY_B]
            t = lk_r[p]
            ft[j] = t
            if a >= 0:
                dy[n + a] -= t
            if b >= 0:
                dy[n + b] += t
    for i in range(n):
        dy[n + i] *= inv_inertia[i]
    for p in range(nlk):  # locked: zero relative acceleration exactly, not just to round-off
        j = lk_idx[p]
        a = fc_body[j, BODY_A]
        b = fc_body[j, BODY_B]
        if b < 0:
            dy[n + a] = 0.0
        elif a < 0:
            dy[n + b] = 0.0
        else:
            dy[n + b] = dy[n + a]


@njit(cache=True)
def init_modes(y, md, fs, m):
    """Set the exact-form modes from the regions the state ``y`` lies in (locked clutches stay
    locked; a slipping one takes the sign of its slip)."""
    n = m.inv_inertia.shape[0]
    for j in range(m.mesh_body.shape[0]):
        d, _ = _mesh_gap(y, n, m.mesh_body, m.mesh_par, m.mesh_harm, m.mesh_harm_start, j, True)
        md.mesh_mode[j] = backlash_region(d, m.mesh_par[j, MESH_XB])
    for j in range(m.clutch_body.shape[0]):
        a = m.clutch_body[j, BODY_A]
        b = m.clutch_body[j, BODY_B]
        md.clutch_stage[j] = clutch_stage_region(y[a] - y[b], m.clutch_par[j, CD_PHI])
        md.clutch_dir[j] = _sign(y[n + a] - y[n + b])
    for j in range(m.bl_body.shape[0]):
        d, _ = _backlash_rel(y, n, m.bl_body, fs.bl_ref, j)
        md.bl_mode[j] = backlash_region(d, m.bl_par[j, BL_XB])
    for j in range(m.fc_body.shape[0]):
        w = _spd(y, n, m.fc_body[j, BODY_A]) - _spd(y, n, m.fc_body[j, BODY_B])
        if md.fc_mode[j] != FRICTION_LOCKED and w != 0.0:
            md.fc_mode[j] = _sign(w)


@njit(cache=True)
def _engage_dogs(y, s, md, fs, m):
    """Synchronizer ``s`` enters phase SYNC_ENGAGED: the dog gap nearest to the relative angle; a
    sleeve tooth landing outside the clearance is indexed by the chamfers to the flank (touching,
    no overlap)."""
    g = m.sy_int[s, SY_GEAR]
    sh = m.sy_int[s, SY_SHAFT]
    bj = m.sy_int[s, SY_BACKLASH_ROW]
    pitch = m.sy_par[s, SY_DOG_PITCH]
    rel = y[g] - y[sh]
    ref = math.floor(rel / pitch + 0.5) * pitch  # centre of the nearest dog gap
    b = m.bl_par[bj, BL_XB]
    off = rel - ref
    if off > b:
        ref = rel - b  # the chamfers index the gear until the flanks just touch
    elif off < -b:
        ref = rel + b
    fs.bl_ref[bj] = ref
    md.bl_mode[bj] = backlash_region(rel - ref, m.bl_par[bj, BL_XB])
    md.sy_phase[s] = SYNC_ENGAGED


@njit(cache=True)
def _lock(y, j, md, m):
    """Slip of friction row ``j`` reached zero: lock it, the two speeds set to their common,
    momentum-conserving value (the caller then checks that the holding torque fits the capacity,
    :func:`_release_if_over`)."""
    n = m.inv_inertia.shape[0]
    a = m.fc_body[j, BODY_A]
    b = m.fc_body[j, BODY_B]
    if a >= 0 and b >= 0:
        ia = 1.0 / m.inv_inertia[a]
        ib = 1.0 / m.inv_inertia[b]
        w = (ia * y[n + a] + ib * y[n + b]) / (ia + ib)
        y[n + a] = w
        y[n + b] = w
    elif a >= 0:
        y[n + a] = 0.0
    elif b >= 0:
        y[n + b] = 0.0
    md.fc_mode[j] = FRICTION_LOCKED


@njit(cache=True)
def _release_if_over(j, ft, md, fs):
    """A locked friction row ``j`` whose holding torque ``ft[j]`` exceeds its capacity slips in
    the torque's direction; True if it was released."""
    t = ft[j]
    if abs(t) > fs.fc_cap[j]:
        md.fc_mode[j] = 1 if t > 0.0 else -1
        return True
    return False


@njit(cache=True)
def _refresh_inputs(y, md, fs, inp, m, step_s):
    """Start of a step of ``step_s`` (s): synchronizer phases and friction capacities from the held
    inputs ``u``, then the slip sign of each friction row (a row at zero slip tries to hold;
    ``settle`` of :func:`_advance_of` releases those that cannot). A cone's axial force rises
    linearly over its ``cone_force_rise_s`` from the first step in contact (held per step)."""
    u = inp.u
    n = m.inv_inertia.shape[0]
    for s in range(m.sy_int.shape[0]):
        g = m.sy_int[s, SY_GEAR]
        sh = m.sy_int[s, SY_SHAFT]
        x = m.sy_int[s, SY_SIDE] * u[m.sy_int[s, SY_U]]  # sleeve position seen from this gear (m)
        x_cone = m.sy_par[s, SY_CONE_M]
        x_dog = m.sy_par[s, SY_DOG_M]
        ph = md.sy_phase[s]
        was_cone = ph == SYNC_CONE
        if ph == SYNC_ENGAGED and x < x_dog:
            ph = SYNC_FREE_FLY  # dogs pulled out
        if ph != SYNC_NEUTRAL and x < x_cone:
            ph = SYNC_NEUTRAL  # back to neutral
        w = y[n + g] - y[n + sh]
        if ph == SYNC_NEUTRAL and x >= x_cone:
            ph = SYNC_CONE if w != 0.0 else SYNC_FREE_FLY  # cone contact; nothing to synchronize at equal speeds
        md.sy_phase[s] = ph
        if ph == SYNC_FREE_FLY and x >= x_dog:
            _engage_dogs(y, s, md, fs, m)
        fj = m.sy_int[s, SY_FRICTION_ROW]
        if md.sy_phase[s] == SYNC_CONE:
            if not was_cone:
                fs.sy_tc[s] = 0.0  # cone contact starts: the fork force builds up from zero
            fs.sy_tc[s] += step_s
            rise = m.sy_par[s, SY_RISE_S]
            frac = 1.0 if rise <= 0.0 else min(1.0, fs.sy_tc[s] / rise)
            fs.fc_cap[fj] = frac * m.sy_par[s, SY_CONE_TORQUE]  # T_cone = mu F R / sin(alpha), F rising over cone_force_rise_s
        else:
            fs.fc_cap[fj] = 0.0
        md.fc_mode[fj] = 1 if w >= 0.0 else -1  # a cone never locks: it releases (EVENT_SLIP_ZERO)
    for j in range(m.fc_body.shape[0]):
        src = m.fc_src[j]
        if src == U_BRAKE:
            fs.fc_cap[j] = max(0.0, m.fc_par[j, FC_PER_PA] * u[U_BRAKE])  # brake: torque per pressure * p
        elif src >= 0:
            fs.fc_cap[j] = max(0.0, u[src] + m.fc_par[j, FC_KISS])  # commanded capacity + kiss-point offset
        if m.fc_sync[j] < 0:
            w = _spd(y, n, m.fc_body[j, BODY_A]) - _spd(y, n, m.fc_body[j, BODY_B])
            if w != 0.0 and md.fc_mode[j] != FRICTION_LOCKED:
                md.fc_mode[j] = _sign(w)
            elif w == 0.0:
                md.fc_mode[j] = FRICTION_LOCKED  # try to hold; released below if it cannot


@njit(cache=True, inline="always")
def _hermite(g0, v0, g1, v1, s):
    """Cubic Hermite interpolant on [0, 1] (v0, v1 = derivatives times the step)."""
    s2 = s * s
    s3 = s2 * s
    return (2 * s3 - 3 * s2 + 1) * g0 + (s3 - 2 * s2 + s) * v0 + (-2 * s3 + 3 * s2) * g1 + (s3 - s2) * v1


@njit(cache=True)
def hermite_root(g0, v0, g1, v1):
    """Earliest s in [0, 1] where the Hermite cubic reaches the sign of g1 (0 if g0 already has it)."""
    if g0 == 0.0 or (g0 > 0.0) == (g1 > 0.0):
        return 0.0
    lo = 0.0
    glo = g0
    hi = 1.0
    # earliest bracket on a coarse grid, then bisection
    for q in range(1, 9):
        s = q / 8.0
        gs = _hermite(g0, v0, g1, v1, s) if q < 8 else g1
        if (gs > 0.0) != (glo > 0.0) or gs == 0.0:
            hi = s
            break
        lo = s
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        gm = _hermite(g0, v0, g1, v1, mid)
        if (gm > 0.0) == (glo > 0.0) and gm != 0.0:
            lo = mid
        else:
            hi = mid
        if hi - lo < 1e-15:
            break
    return hi


# Stage numbers of _stages_of: np.int64, not int literals, so that numba compiles ``stages`` once
# and not once per literal argument (it specialises on Literal[int] arguments: 3 x 4 s, measured)
STAGE_K1 = np.int64(0)       # k1 = f(y)
STAGE_K2 = np.int64(1)       # k2 = f(y + hh/2 k1), the first inner stage
STAGE_K3 = np.int64(2)       # k3 = f(y + hh/2 k2)
STAGE_K4 = np.int64(3)       # k4 = f(y + hh k3), the last inner stage, then y_out
STAGE_F1 = np.int64(4)       # f1 = f(y_out)


def _stages_of(body, inline=False):
    """The RK4 stages over one right-hand-side body (``_rhs_fast`` or ``_rhs_full``): classical RK4
    is written once, here, and compiled once per body, the body inlined at its one call site
    (``inline``: the stages themselves are inlined into their caller, :func:`advance_plain`).

    ``stages(first, last, hh, y, y_out, md, fs, inp, m, sc)`` evaluates stages ``first..last`` of
    one step of ``hh`` (s) from ``y`` on the rows of ``sc.rk`` (``arrays.RK_*``): stage 0 is
    k1 = f(y) (mesh forces and friction torques into row ``AT_Y`` of ``sc.mf`` / ``sc.ft``),
    stages 1-3 are k2 = f(y + hh/2 k1), k3 = f(y + hh/2 k2), k4 = f(y + hh k3), after which
    ``y_out = y + hh/6 (k1 + 2 k2 + 2 k3 + k4)`` (``y_out`` may be ``y``), and stage 4 is
    f1 = f(y_out) (row ``AT_Y1``). ``(STAGE_K1, STAGE_K1)`` is one evaluation of the right-hand side;
    ``(STAGE_K2, STAGE_F1)`` a step from a known k1 with its end derivative (the next step's k1)."""

    @njit(**({"inline": "always"} if inline else {"_nrt": False}))  # cached inside its callers (advance_*)
    @own_name(f"stages_{body.py_func.__name__}{'_inline' if inline else ''}")
    def stages(first, last, hh, y, y_out, md, fs, inp, m, sc):
        rk, mfw, ftw = sc.rk, sc.mf, sc.ft
        k1, k2, k3, k4, yt, f1 = rk[RK_K1], rk[RK_K2], rk[RK_K3], rk[RK_K4], rk[RK_YT], rk[RK_F1]
        ny = y.shape[0]
        for stage in range(first, last + 1):
            if stage == STAGE_K1:
                at, ks, mf, ft = y, k1, mfw[AT_Y], ftw[AT_Y]
            elif stage == STAGE_F1:
                at, ks, mf, ft = y_out, f1, mfw[AT_Y1], ftw[AT_Y1]
            else:
                c = hh if stage == STAGE_K4 else 0.5 * hh
                prev = k1 if stage == STAGE_K2 else (k2 if stage == STAGE_K3 else k3)
                for i in range(ny):
                    yt[i] = y[i] + c * prev[i]
                ks = k2 if stage == STAGE_K2 else (k3 if stage == STAGE_K3 else k4)
                at, mf, ft = yt, mfw[AT_STAGE], ftw[AT_STAGE]
            body(at, ks, mf, ft, md, fs, inp, m, sc)
            if stage == STAGE_K4:
                sixth = hh / 6.0
                for i in range(ny):
                    y_out[i] = y[i] + sixth * (((k1[i] + 2.0 * k2[i]) + 2.0 * k3[i]) + k4[i])

    return stages


_stages_fast = _stages_of(_rhs_fast)
_stages_full = _stages_of(_rhs_full)
_stages_plain = _stages_of(_rhs_fast, inline=True)


@njit(cache=True, inline="always")
def _record(y, dy, mf, row, out_disp, out_vel, out_acc, out_force, m, n):
    """Mesh sample ``row``: delta, its rate (state ``y``), its acceleration (derivative ``dy``) and
    the mesh force of every mesh."""
    for j in range(m.mesh_body.shape[0]):
        out_disp[row, j] = _mesh_lin(y, 0, m.mesh_body, m.mesh_par, j, True)
        out_vel[row, j] = _mesh_lin(y, n, m.mesh_body, m.mesh_par, j, True)
        out_acc[row, j] = _mesh_lin(dy, n, m.mesh_body, m.mesh_par, j, True)  # dy[n:] = accelerations
        out_force[row, j] = mf[j]


@njit(cache=True, inline="always")
def _contact_root(g0, v0, g1, v1, xb, mode, r):
    """Crossing of a contact boundary for a backlash-type element (mode -> r), see _find_event."""
    if mode > 0:
        bnd = xb
    elif mode < 0:
        bnd = -xb
    else:
        bnd = xb if r > 0 else -xb
    return hermite_root(g0 - bnd, v0, g1 - bnd, v1)


@njit(cache=True, _nrt=False)
def _find_event(y, f0, ft0, y1, f1, ft1, rem, md, fs, m, ev):
    """Earliest mode switch in the trial step y -> y1; ev = (EVENT_* kind, index, new mode).
    Returns s or 2 (none).

    Kinds (codes.py): mesh contact, clutch-damper stage, clutch-damper direction, backlash / dog
    contact, friction slip reaches zero, locked friction breaks away.

    Arrays taken out of the records once, at the top (see ``_rhs_terms``)."""
    mesh_body, mesh_par, mesh_exact = m.mesh_body, m.mesh_par, m.mesh_exact
    clutch_body, clutch_par, clutch_exact = m.clutch_body, m.clutch_par, m.clutch_exact
    bl_body, bl_par, bl_exact, bl_sync = m.bl_body, m.bl_par, m.bl_exact, m.bl_sync
    fc_body, fc_sync = m.fc_body, m.fc_sync
    mesh_mode, clutch_stage, clutch_dir = md.mesh_mode, md.clutch_stage, md.clutch_dir
    bl_mode, fc_mode, sy_phase = md.bl_mode, md.fc_mode, md.sy_phase
    fc_cap, bl_ref = fs.fc_cap, fs.bl_ref
    n = m.inv_inertia.shape[0]
    best = 2.0
    for j in range(mesh_body.shape[0]):
        if not mesh_exact[j]:
            continue
        xb = mesh_par[j, MESH_XB]
        d1, v1 = _mesh_gap(y1, n, mesh_body, mesh_par, m.mesh_harm, m.mesh_harm_start, j, True)
        r = backlash_region(d1, xb)
        mode = mesh_mode[j]
        if r == mode:
            continue
        g0, v0 = _mesh_gap(y, n, mesh_body, mesh_par, m.mesh_harm, m.mesh_harm_start, j, True)
        s = _contact_root(g0, v0 * rem, d1, v1 * rem, xb, mode, r)
        if s < best:
            best = s
            ev[0] = EVENT_MESH_CONTACT
            ev[1] = j
            ev[2] = mode + (1 if r > mode else -1)
    for j in range(clutch_body.shape[0]):
        if not clutch_exact[j]:
            continue
        a = clutch_body[j, BODY_A]
        b = clutch_body[j, BODY_B]
        phi = clutch_par[j, CD_PHI]
        d1 = y1[a] - y1[b]
        r = clutch_stage_region(d1, phi)
        mode = clutch_stage[j]
        if r != mode:
            s = _contact_root(y[a] - y[b], (y[n + a] - y[n + b]) * rem, d1, (y1[n + a] - y1[n + b]) * rem, phi, mode, r)
            if s < best:
                best = s
                ev[0] = EVENT_CLUTCH_STAGE
                ev[1] = j
                ev[2] = mode + (1 if r > mode else -1)
        dv1 = y1[n + a] - y1[n + b]
        rd = _sign(dv1)
        if rd != 0 and rd != clutch_dir[j]:
            g0 = y[n + a] - y[n + b]
            if clutch_dir[j] == 0:
                s = 0.0
            else:
                s = hermite_root(g0, (f0[n + a] - f0[n + b]) * rem, dv1, (f1[n + a] - f1[n + b]) * rem)
            if s < best:
                best = s
                ev[0] = EVENT_CLUTCH_DIRECTION
                ev[1] = j
                ev[2] = rd
    for j in range(bl_body.shape[0]):
        if not _backlash_active(bl_sync, sy_phase, j) or not bl_exact[j]:
            continue
        xb = bl_par[j, BL_XB]
        d1, v1 = _backlash_rel(y1, n, bl_body, bl_ref, j)
        r = backlash_region(d1, xb)
        mode = bl_mode[j]
        if r == mode:
            continue
        g0, v0 = _backlash_rel(y, n, bl_body, bl_ref, j)
        s = _contact_root(g0, v0 * rem, d1, v1 * rem, xb, mode, r)
        if s < best:
            best = s
            ev[0] = EVENT_BACKLASH_CONTACT
            ev[1] = j
            ev[2] = mode + (1 if r > mode else -1)
    for j in range(fc_body.shape[0]):
        mode = fc_mode[j]
        sy = fc_sync[j]
        cap = fc_cap[j]
        a = fc_body[j, BODY_A]
        b = fc_body[j, BODY_B]
        if mode != FRICTION_LOCKED:
            if sy >= 0:
                if sy_phase[sy] != SYNC_CONE:
                    continue
            elif cap == 0.0:
                continue  # open: no torque, its slip direction is re-derived at the next step
            w1 = _spd(y1, n, a) - _spd(y1, n, b)
            if mode * w1 > 0.0:
                continue
            g0 = _spd(y, n, a) - _spd(y, n, b)
            v0 = (_spd(f0, n, a) - _spd(f0, n, b)) * rem
            v1 = (_spd(f1, n, a) - _spd(f1, n, b)) * rem
            s = hermite_root(g0, v0, w1, v1) if w1 != 0.0 else 1.0
            if s < best:
                best = s
                ev[0] = EVENT_SLIP_ZERO
                ev[1] = j
                ev[2] = FRICTION_LOCKED
        else:
            t1 = abs(ft1[j])
            if t1 <= cap:
                continue
            t0 = abs(ft0[j])
            s = (cap - t0) / (t1 - t0) if (t0 < cap and t1 > t0) else 0.0
            if s < best:
                best = s
                ev[0] = EVENT_BREAK_AWAY
                ev[1] = j
                ev[2] = 1 if ft1[j] > 0.0 else -1
    return best


@njit(cache=True)
def _apply_event(y, ev, md, fs, inp, m):
    """Switch the mode named by ``ev`` at state ``y``. Returns True when a friction row was locked
    (its holding torque is then checked against its capacity, :func:`_release_if_over`)."""
    kind = ev[0]
    j = ev[1]
    if kind == EVENT_MESH_CONTACT:
        md.mesh_mode[j] = ev[2]
    elif kind == EVENT_CLUTCH_STAGE:
        md.clutch_stage[j] = ev[2]
    elif kind == EVENT_CLUTCH_DIRECTION:
        md.clutch_dir[j] = ev[2]
    elif kind == EVENT_BACKLASH_CONTACT:
        md.bl_mode[j] = ev[2]
    elif kind == EVENT_SLIP_ZERO:
        s = m.fc_sync[j]
        if s < 0:
            _lock(y, j, md, m)
            return True
        # speeds matched: the blocker ring releases the sleeve, the cone opens
        md.sy_phase[s] = SYNC_FREE_FLY
        fs.fc_cap[j] = 0.0
        md.fc_mode[j] = -md.fc_mode[j]
        if m.sy_int[s, SY_SIDE] * inp.u[m.sy_int[s, SY_U]] >= m.sy_par[s, SY_DOG_M]:
            _engage_dogs(y, s, md, fs, m)
    else:  # EVENT_BREAK_AWAY
        md.fc_mode[j] = ev[2]
    return False


def _advance_of(stages):
    """:func:`advance_fast` / :func:`advance_full`: one exchange step over one ``stages`` instance
    (written once, compiled per right-hand-side body, so a driveline compiles only its own).

    The closures here are not cached themselves: numba keys a closure's cache entry on a pickle of
    its cell contents, and a pickled dispatcher holds a per-process UUID, so every process missed
    (a warm start recompiled them: 11 s instead of 1). They are compiled into the module-level
    entry points, which are cached and load without compiling anything."""

    @njit(_nrt=False)
    @own_name(f"settle_{stages.py_func.__name__}")
    def settle(y, md, fs, inp, m, sc):
        """Locked friction rows that cannot hold at the step start break away, the worst first."""
        ft0 = sc.ft[AT_Y]
        nf = m.fc_body.shape[0]
        for _ in range(nf + 1):
            stages(STAGE_K1, STAGE_K1, 0.0, y, y, md, fs, inp, m, sc)
            worst = -1
            excess = 0.0
            for j in range(nf):
                if md.fc_mode[j] == FRICTION_LOCKED:
                    e = abs(ft0[j]) - fs.fc_cap[j]
                    if e > excess:
                        excess = e
                        worst = j
            if worst < 0:
                break
            md.fc_mode[worst] = 1 if ft0[worst] > 0.0 else -1

    @njit(_nrt=False)
    @own_name(f"advance_{stages.py_func.__name__}")
    def advance(y, md, fs, n_sub, h, step_s, sub_per_sample, exact, inp, m, sc, out_disp, out_vel, out_acc,
                out_force, ev_count):
        """Integrate one exchange step of ``n_sub`` RK4 substeps of ``h`` (s), in place on ``y``
        (``step_s``: the step's length, s; ``n_sub`` 0 only refreshes the modes and evaluates f(y)).

        Starts with the step's inputs ``inp`` (:func:`_refresh_inputs`, then ``settle``). Each
        substep is a trial RK4 step from (y, k1) to y1 with f1 = f(y1) (the next k1). With
        ``exact`` (some element has a piecewise mode), a mode switch inside the trial is located
        (:func:`_find_event`), the step is redone up to it, the mode switched and the rest of the
        substep integrated (at most ``MAX_EVENTS`` switches per substep). Mesh sample ``q`` (rows
        of the ``out_*`` buffers, shape (n_sub // sub_per_sample, n_meshes)) is taken at the start
        of substep ``q * sub_per_sample``. ``md``, ``fs`` are updated in place; afterwards
        ``sc.rk[RK_K1]``, ``sc.mf[AT_Y]``, ``sc.ft[AT_Y]`` and ``sc.nl`` hold f(y) and the element
        outputs at the end state (read by :func:`coupling_outputs`). Returns the number of mode
        switches located; ``ev_count`` (int64, ``codes.N_EVENT_COUNTS``) accumulates them by
        ``EVENT_*`` kind (``EVENT_MAX_EVENTS``: substeps that hit ``MAX_EVENTS``).

        Compiled without numba's reference counting (``_nrt=False``, it allocates nothing): with
        it, the record arguments of the calls per substep cost more reference-count updates than
        the right-hand side itself (perf, seed 004 model: 164 -> 73 us per 1 ms step)."""
        _refresh_inputs(y, md, fs, inp, m, step_s)
        if m.fc_body.shape[0] > 0:
            settle(y, md, fs, inp, m, sc)
        n = m.inv_inertia.shape[0]
        ny = 2 * n
        nm = m.mesh_body.shape[0]
        nf = m.fc_body.shape[0]
        rk, ev = sc.rk, sc.ev
        k1, y1, f1 = rk[RK_K1], rk[RK_Y1], rk[RK_F1]
        mf0, mf1, ft0, ft1 = sc.mf[AT_Y], sc.mf[AT_Y1], sc.ft[AT_Y], sc.ft[AT_Y1]
        n_events = 0
        stages(STAGE_K1, STAGE_K1, 0.0, y, y, md, fs, inp, m, sc)  # k1 = f(y)
        for i in range(n_sub):
            if i % sub_per_sample == 0:
                _record(y, k1, mf0, i // sub_per_sample, out_disp, out_vel, out_acc, out_force, m, n)
            rem = h
            nev = 0
            while True:
                stages(STAGE_K2, STAGE_F1, rem, y, y1, md, fs, inp, m, sc)  # trial step: y1, f1 = f(y1)
                s = _find_event(y, k1, ft0, y1, f1, ft1, rem, md, fs, m, ev) if exact else 2.0
                if s > 1.5 or nev >= MAX_EVENTS:
                    for q in range(ny):
                        y[q] = y1[q]
                    if s <= 1.5:  # too many switches in one substep: accept the end state's modes
                        ev_count[EVENT_MAX_EVENTS] += 1
                        init_modes(y, md, fs, m)
                        stages(STAGE_K1, STAGE_K1, 0.0, y, y, md, fs, inp, m, sc)
                    else:
                        for q in range(ny):
                            k1[q] = f1[q]
                        for q in range(nm):
                            mf0[q] = mf1[q]
                        for q in range(nf):
                            ft0[q] = ft1[q]
                    break
                hs = s * rem
                if hs > 0.0:
                    stages(STAGE_K2, STAGE_K4, hs, y, y, md, fs, inp, m, sc)  # redo up to the switch, in place
                locked = _apply_event(y, ev, md, fs, inp, m)
                ev_count[ev[0]] += 1
                nev += 1
                n_events += 1
                rem -= hs
                stages(STAGE_K1, STAGE_K1, 0.0, y, y, md, fs, inp, m, sc)  # k1 in the new mode
                if locked and _release_if_over(ev[1], ft0, md, fs):
                    stages(STAGE_K1, STAGE_K1, 0.0, y, y, md, fs, inp, m, sc)
                if rem <= 1e-12 * h:
                    break
        return n_events

    return advance


_advance_fast = _advance_of(_stages_fast)
_advance_full = _advance_of(_stages_full)


@njit(cache=True, _nrt=False, nogil=True)  # the GIL is free while a step integrates (simulate's writer thread)
def advance_fast(y, md, fs, n_sub, h, step_s, sub_per_sample, exact, inp, m, sc, out_disp, out_vel, out_acc,
                 out_force, ev_count):
    """One exchange step on ``_rhs_fast`` (the ``advance`` of :func:`_advance_of`, documented there)."""
    return _advance_fast(y, md, fs, n_sub, h, step_s, sub_per_sample, exact, inp, m, sc, out_disp, out_vel, out_acc,
                         out_force, ev_count)  # fmt: skip


@njit(cache=True, _nrt=False, nogil=True)  # the GIL is free while a step integrates (simulate's writer thread)
def advance_full(y, md, fs, n_sub, h, step_s, sub_per_sample, exact, inp, m, sc, out_disp, out_vel, out_acc,
                 out_force, ev_count):
    """One exchange step on ``_rhs_full`` (the ``advance`` of :func:`_advance_of`, documented there)."""
    return _advance_full(y, md, fs, n_sub, h, step_s, sub_per_sample, exact, inp, m, sc, out_disp, out_vel, out_acc,
                         out_force, ev_count)  # fmt: skip


@njit(cache=True, _nrt=False, nogil=True)  # the GIL is free while a step integrates (simulate's writer thread)
def advance_plain(y, md, fs, n_sub, h, step_s, sub_per_sample, exact, inp, m, sc, out_disp, out_vel, out_acc,
                  out_force, ev_count):  # noqa: ARG001 - the signature of advance_fast
    """:func:`advance_fast` of a driveline whose every element is smoothed (no mode can switch):
    plain RK4 with the stages inlined into the substep loop (a call per substep cost the seed 004
    model 15 % of its speed, measured), and f(y) at the end state as the last evaluation."""
    _refresh_inputs(y, md, fs, inp, m, step_s)
    n = m.inv_inertia.shape[0]
    k1, y1, mf0 = sc.rk[RK_K1], sc.rk[RK_Y1], sc.mf[AT_Y]
    for i in range(n_sub + 1):
        _stages_plain(STAGE_K1, STAGE_K4 if i < n_sub else STAGE_K1, h, y, y1, md, fs, inp, m, sc)
        if i == n_sub:
            break
        if i % sub_per_sample == 0:
            _record(y, k1, mf0, i // sub_per_sample, out_disp, out_vel, out_acc, out_force, m, n)
        for q in range(2 * n):
            y[q] = y1[q]
    return 0


def integrator_for(m) -> tuple:
    """``(advance, exact)`` for the model arrays ``m``: :func:`advance_fast` for drivelines without
    friction rows, nl elements, planetary carriers or oil films (:func:`advance_plain` if, besides,
    every element is smoothed), else :func:`advance_full`; ``exact``: some element has a mode that
    can switch. Each driveline compiles only the kernel it runs on."""
    fast = (m.fc_body.shape[0] == 0 and m.nl_kind.shape[0] == 0 and float(m.mesh_oil[:, OIL_ON].sum()) == 0.0
            and not np.any(m.mesh_body[:, MESH_BODY_C] >= 0))  # fmt: skip
    exact = not fast or bool(np.any(m.mesh_exact) or np.any(m.clutch_exact) or np.any(m.bl_exact))
    if not fast:
        return advance_full, True
    return (advance_fast if exact else advance_plain), exact


@njit(cache=True)
def coupling_outputs(y, md, fs, inp, m, sc, cmap, out_torque, out_loss):
    """Transmitted torque T (N m) and loss power (W) of every coupling at the end state ``y`` of the
    :func:`advance_fast` / :func:`advance_full` call just made, from the same laws as the
    right-hand side (mesh forces, friction torques and nl outputs of its final evaluation, ``sc``).

    Signs per docs/internal_api.md: T = -tau_a (mesh: r_a*F; drag/load: torque taken from the body;
    planetary set: torque on the sun; synchronizer: cone + dog torque from the gear to the shaft).
    """
    n = m.inv_inertia.shape[0]
    mf = sc.mf[AT_Y]  # mesh forces and friction torques (locked: constraint torques) at y
    ft = sc.ft[AT_Y]
    for c in range(cmap.coupling_kind.shape[0]):
        kind = cmap.coupling_kind[c]
        j = cmap.coupling_local[c]
        tq = 0.0
        loss = 0.0
        if kind == KIND_SHAFT:
            a = m.shaft_body[j, BODY_A]
            b = m.shaft_body[j, BODY_B]
            tq, loss = _shaft(m.shaft_par, j, y[a] - y[b], y[n + a] - y[n + b])
        elif kind == KIND_CLUTCH:
            a = m.clutch_body[j, BODY_A]
            b = m.clutch_body[j, BODY_B]
            tq, loss = _clutch(m.clutch_par, j, y[a] - y[b], y[n + a] - y[n + b], m.clutch_exact[j],
                                         md.clutch_stage[j], md.clutch_dir[j])  # friction part only # fmt: skip
        elif kind == KIND_MESH or kind == KIND_PLANETARY:
            j0 = j if kind == KIND_MESH else cmap.pl_range[j, PL_FIRST]
            j1 = j0 + 1 if kind == KIND_MESH else j0 + cmap.pl_range[j, PL_COUNT]
            for q in range(j0, j1):
                if kind == KIND_MESH or (q - j0) % 2 == 0:  # planetary: the sun meshes (even rows)
                    tq += m.mesh_par[q, MESH_RA] * mf[q]
                loss += _mesh_force(y, n, m.mesh_body, m.mesh_par, m.mesh_exact, m.mesh_harm, m.mesh_harm_start, m.mesh_oil,
                                     md.mesh_mode, q, True)[1]  # fmt: skip
        elif kind == KIND_DRAG:
            tq, loss = viscous_law(y[n + m.drag_body[j]], m.drag_par[j])
        elif kind == KIND_RELDRAG:
            a = m.reldrag_body[j, BODY_A]
            b = m.reldrag_body[j, BODY_B]
            tq, loss = viscous_law(y[n + a] - y[n + b], m.reldrag_par[j])
        elif kind == KIND_LOAD:
            tq, loss = _load(m.load_par, j, y[n + m.load_body[j]])
        elif kind == KIND_NL:
            tq = sc.nl[NL_T, j]
            loss = sc.nl[NL_LOSS, j]
        elif kind == KIND_BACKLASH or kind == KIND_SYNC:
            bj = j if kind == KIND_BACKLASH else m.sy_int[j, SY_BACKLASH_ROW]
            if kind == KIND_SYNC:
                fj = m.sy_int[j, SY_FRICTION_ROW]
                w = y[n + m.fc_body[fj, BODY_A]] - y[n + m.fc_body[fj, BODY_B]]
                tq += ft[fj]
                loss += ft[fj] * w
            if _backlash_active(m.bl_sync, md.sy_phase, bj):
                d, dd = _backlash_rel(y, n, m.bl_body, fs.bl_ref, bj)
                t_bl, l_bl = _backlash(m.bl_par, bj, d, dd, m.bl_exact[bj], md.bl_mode[bj])
                tq += t_bl
                loss += l_bl
        else:  # KIND_FRICTION: clutch / brake
            a = m.fc_body[j, BODY_A]
            b = m.fc_body[j, BODY_B]
            tq = ft[j]
            loss = ft[j] * (_spd(y, n, a) - _spd(y, n, b))
        out_torque[c] = tq
        out_loss[c] = loss
