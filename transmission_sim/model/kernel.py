"""Numba kernels: right-hand side, fixed-step RK4 and one exchange step (:func:`advance`).

Pure functions over the flat arrays of :class:`~transmission_sim.model.compile.CompiledModel`
(passed as the tuple ``m = cm.kernel_args()``); no globals, no allocation inside the substep loop.

State ``y = [theta_0 .. theta_{n-1}, omega_0 .. omega_{n-1}]`` (rad, rad/s), model body order;
body index -1 is the housing (``ground``: angle and speed 0). Equations of motion:
``I_i * domega_i/dt = sum of element torques on i`` (004 eq. 15-20), with the engine torque on
the engine body evaluated at every RK4 stage against that body's own angle::

    T_E = T_m + sum_j A_j * sin(order_j * theta_engine + phase_j)        (004 eq. 21)

The right-hand side is autonomous within a step (time enters through the angles and the step's
held actuator inputs ``u``), so RK4 needs no time.

Argument bundles (tuples, so that the signatures stay short):

- ``md`` int64 modes ``(mesh_mode, clutch_stage, clutch_dir, bl_mode, fc_mode, sy_phase)``;
- ``fs`` float64 element states ``(fc_cap, bl_ref, sy_tc)``: friction capacity (N m) for the step,
  dog-gap centre (rad) of each backlash row, time in cone contact (s) of each synchronizer;
- ``inp`` the step's inputs ``(eng_body, eng_mean, eng_order, eng_amp, eng_phase, u)``;
- ``sc`` scratch ``(lk_idx, lk_a, lk_r)`` of the locked-clutch solve.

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

from .elements.clutch_damper import clutch_stage_region, clutch_torque_exact, clutch_torque_smoothed
from .elements.gear_mesh import backlash_exact, backlash_region, backlash_smoothed, mesh_stiffness
from .elements.nl_dispatch import nl_torque
from .elements.oil_film import oil_film_force, oil_film_force_loss
from .elements.shaft import shaft_torque

__all__ = ["MAX_EVENTS", "advance", "coupling_outputs", "init_modes", "refresh_modes", "rhs"]

MAX_EVENTS = 8
_U_BRAKE = 1  # compile.U_BRAKE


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
def _damping_weight(hc, always):
    """Weight of the viscous term: the contact weight ``hc`` of the backlash function, or 1 in the
    gap too with ``damping: always`` (``always`` = 1.0; 003 eq. 1-3 write c outside f_b)."""
    return hc + always * (1.0 - hc)


@njit(cache=True, _nrt=False)
def rhs(y, dy, mf, ft, md, fs, inp, m, sc):
    """dy = f(y); also writes the mesh force F (N) of every mesh into ``mf`` and the torque of
    every friction row (N m, transmitted from body_a) into ``ft``."""
    _rhs_full(y, dy, mf, ft, md, fs, inp, m, sc)


@njit(cache=True, _nrt=False)
def rhs_fast(y, dy, mf, ft, md, fs, inp, m, sc):  # noqa: ARG001 - same signature as rhs
    """:func:`rhs` of a driveline without nl elements, friction rows, carriers or oil films."""
    _rhs_fast(y, dy, mf, md, fs, inp, m)


@njit(cache=True, inline="always")
def _rhs_of(fast, y, dy, mf, ft, md, fs, inp, m, sc):
    """:func:`rhs_fast` or :func:`rhs` (plain calls: only the hot loops inline a body)."""
    if fast:
        rhs_fast(y, dy, mf, ft, md, fs, inp, m, sc)
    else:
        rhs(y, dy, mf, ft, md, fs, inp, m, sc)


@njit(cache=True, inline="always")
def _rhs_fast(y, dy, mf, md, fs, inp, m):
    """:func:`rhs` of a driveline without nl elements, friction rows, planetary carriers or oil
    films (the seed 003 / 004 element set).

    Two bodies of the right-hand side, each numba-inlined only into its own hot loop: ``_rhs_full``
    in ``_rk4``, this one in ``_rk4_fast`` and the plain-RK4 path of ``advance``. The nl and
    friction sections in the same body cost drivelines that have none of them 40-60 % of their
    speed (measured). The hot functions (``rhs``, ``rhs_fast``, ``_rk4``, ``_rk4_fast``,
    ``_find_event``, ``_integrate``) are compiled with ``_nrt=False`` (no reference counting: they
    allocate nothing), so a call passes its ~50 arrays without a reference-count update each; with
    the updates, perf showed them at two thirds of the kernel's time."""
    _rhs_terms(y, dy, mf, md, fs, inp, m, False)
    inv_inertia = m[0]
    n = inv_inertia.shape[0]
    for i in range(n):
        dy[n + i] *= inv_inertia[i]


@njit(cache=True, inline="always")
def _rhs_full(y, dy, mf, ft, md, fs, inp, m, sc):
    """:func:`rhs` for any driveline: the common terms, the nl couplings and the friction rows."""
    _rhs_terms(y, dy, mf, md, fs, inp, m, True)
    inv_inertia = m[0]
    nl_kind, nl_body, nl_par = m[17], m[18], m[19]
    fc_body = m[24]
    fc_mode = md[4]
    fc_cap = fs[0]
    u = inp[5]
    n = inv_inertia.shape[0]
    # speed/angle couplings (elements/nl_dispatch.py)
    for j in range(nl_kind.shape[0]):
        a = nl_body[j, 0]
        b = nl_body[j, 1]
        t, _ = nl_torque(nl_kind[j], _ang(y, a) - _ang(y, b), _spd(y, n, a), _spd(y, n, b), nl_par[j], u)
        if a >= 0:
            dy[n + a] -= t
        if b >= 0:
            dy[n + b] += t
    _friction(dy, ft, fc_body, fc_mode, fc_cap, inv_inertia, sc[0], sc[1], sc[2])  # + torques -> accelerations


@njit(cache=True, inline="always")
def _rhs_terms(y, dy, mf, md, fs, inp, m, full):
    """Torque sums in ``dy[n:]`` (and dy[:n] = speeds): engine, shafts, clutch dampers, meshes,
    drags, loads, torsional backlash and dogs; with ``full`` (a constant at each call site, so the
    compiler drops the dead code) also the planetary carrier terms and oil films of the meshes."""
    inv_inertia = m[0]
    shaft_body, shaft_par = m[1], m[2]
    clutch_body, clutch_par, clutch_exact = m[3], m[4], m[5]
    mesh_body, mesh_par, mesh_exact, mesh_harm, mesh_harm_start = m[6], m[7], m[8], m[9], m[10]
    drag_body, drag_par, reldrag_body, reldrag_par, load_body, load_par = m[11], m[12], m[13], m[14], m[15], m[16]
    bl_body, bl_par, bl_exact, bl_sync = m[20], m[21], m[22], m[23]
    mesh_oil = m[30]
    mesh_mode, clutch_stage, clutch_dir, bl_mode, _, sy_phase = md
    bl_ref = fs[1]
    eng_body, eng_mean, eng_order, eng_amp, eng_phase, _ = inp
    n = inv_inertia.shape[0]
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
        a = shaft_body[j, 0]
        b = shaft_body[j, 1]
        t = shaft_torque(y[a] - y[b], y[n + a] - y[n + b], shaft_par[j, 0], shaft_par[j, 1])
        dy[n + a] -= t  # tau_a = -T
        dy[n + b] += t  # tau_b = +T
    # clutch dampers
    for j in range(clutch_body.shape[0]):
        a = clutch_body[j, 0]
        b = clutch_body[j, 1]
        d = y[a] - y[b]
        if clutch_exact[j]:
            t, _ = clutch_torque_exact(
                d, clutch_par[j, 0], clutch_par[j, 1], clutch_par[j, 2], clutch_par[j, 3], clutch_par[j, 4],
                clutch_stage[j], clutch_dir[j],
            )  # fmt: skip
        else:
            t, _ = clutch_torque_smoothed(
                d, y[n + a] - y[n + b], clutch_par[j, 0], clutch_par[j, 1], clutch_par[j, 2], clutch_par[j, 3],
                clutch_par[j, 4], clutch_par[j, 5], clutch_par[j, 6],
            )  # fmt: skip
        dy[n + a] -= t  # 004 eq. 15
        dy[n + b] += t  # 004 eq. 16
    # gear meshes (third body: planetary carrier)
    for j in range(mesh_body.shape[0]):
        a = mesh_body[j, 0]
        b = mesh_body[j, 1]
        c3 = mesh_body[j, 2]
        ra = mesh_par[j, 0]
        rb = mesh_par[j, 1]
        rc = mesh_par[j, 6]
        d = ra * y[a] - rb * y[b]  # 004 delta_3..5 (own positive directions)
        dd = ra * y[n + a] - rb * y[n + b]
        if full and c3 >= 0:
            d += rc * y[c3]  # planetary mesh: carrier term
            dd += rc * y[n + c3]
        i0 = mesh_harm_start[j]
        i1 = mesh_harm_start[j + 1]
        k = mesh_par[j, 2]
        if i1 > i0:
            k = mesh_stiffness(y[a], k, mesh_harm, i0, i1)  # 003 eq. 4
        if mesh_exact[j]:
            f, hc = backlash_exact(d, mesh_par[j, 4], mesh_mode[j])  # 004 eq. 13
        else:
            f, hc = backlash_smoothed(d, mesh_par[j, 4], mesh_par[j, 5])  # 004 eq. 14
        hc = _damping_weight(hc, mesh_par[j, 7])  # 003 eq. 1-3 with damping: always
        force = k * f + mesh_par[j, 3] * dd * hc  # F = k f + c ddelta (in contact)
        if full and mesh_oil[j, 0] > 0.0:
            force += oil_film_force(d, dd, mesh_par[j, 4], mesh_oil[j, 1], mesh_oil[j, 2], mesh_oil[j, 3])  # 002 eq. 7-9
        mf[j] = force
        dy[n + a] -= ra * force  # 004 eq. 17: tau_a = -r_a F
        dy[n + b] += rb * force  # 004 eq. 18: tau_b = +r_b F
        if full and c3 >= 0:
            dy[n + c3] -= rc * force  # tau_c = -(d delta / d theta_c) F
    # drags to ground
    for j in range(drag_body.shape[0]):
        i = drag_body[j]
        dy[n + i] -= drag_par[j] * y[n + i]  # 004 eq. 22
    # relative drags
    for j in range(reldrag_body.shape[0]):
        a = reldrag_body[j, 0]
        b = reldrag_body[j, 1]
        t = reldrag_par[j] * (y[n + a] - y[n + b])  # 004 eq. 23, T_D4 = -t on body_a
        dy[n + a] -= t
        dy[n + b] += t
    # loads
    for j in range(load_body.shape[0]):
        i = load_body[j]
        dy[n + i] -= load_par[j, 0] + load_par[j, 1] * y[n + i]
    # torsional backlash and engaged dog teeth
    for j in range(bl_body.shape[0]):
        s = bl_sync[j]
        if s >= 0 and sy_phase[s] != 3:
            continue
        a = bl_body[j, 0]
        b = bl_body[j, 1]
        d = y[a] - y[b] - bl_ref[j]
        dd = y[n + a] - y[n + b]
        if bl_exact[j]:
            f, hc = backlash_exact(d, bl_par[j, 2], bl_mode[j])  # 003 eq. 6 in rotation
        else:
            f, hc = backlash_smoothed(d, bl_par[j, 2], bl_par[j, 3])  # 004 eq. 14 in rotation
        t = bl_par[j, 0] * f + bl_par[j, 1] * dd * _damping_weight(hc, bl_par[j, 4])  # 003 eq. 1-3, clearance torque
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
        if mode == 0:
            lk_idx[nlk] = j
            nlk += 1
            continue
        a = fc_body[j, 0]
        b = fc_body[j, 1]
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
            ap = fc_body[jp, 0]
            bp = fc_body[jp, 1]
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
                aq = fc_body[jq, 0]
                bq = fc_body[jq, 1]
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
            a = fc_body[j, 0]
            b = fc_body[j, 1]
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
        a = fc_body[j, 0]
        b = fc_body[j, 1]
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
    inv_inertia = m[0]
    clutch_body = m[3]
    clutch_par = m[4]
    mesh_body = m[6]
    mesh_par = m[7]
    bl_body, bl_par = m[20], m[21]
    fc_body = m[24]
    mesh_mode, clutch_stage, clutch_dir, bl_mode, fc_mode, _ = md
    bl_ref = fs[1]
    n = inv_inertia.shape[0]
    for j in range(mesh_body.shape[0]):
        a = mesh_body[j, 0]
        b = mesh_body[j, 1]
        d = mesh_par[j, 0] * y[a] - mesh_par[j, 1] * y[b] + mesh_par[j, 6] * _ang(y, mesh_body[j, 2])
        mesh_mode[j] = backlash_region(d, mesh_par[j, 4])
    for j in range(clutch_body.shape[0]):
        a = clutch_body[j, 0]
        b = clutch_body[j, 1]
        clutch_stage[j] = clutch_stage_region(y[a] - y[b], clutch_par[j, 2])
        clutch_dir[j] = _sign(y[n + a] - y[n + b])
    for j in range(bl_body.shape[0]):
        a = bl_body[j, 0]
        b = bl_body[j, 1]
        bl_mode[j] = backlash_region(y[a] - y[b] - bl_ref[j], bl_par[j, 2])
    for j in range(fc_body.shape[0]):
        w = _spd(y, n, fc_body[j, 0]) - _spd(y, n, fc_body[j, 1])
        if fc_mode[j] != 0 and w != 0.0:
            fc_mode[j] = _sign(w)


@njit(cache=True)
def _engage_dogs(y, s, md, fs, m):
    """Synchronizer ``s`` enters phase 3: the dog gap nearest to the relative angle; a sleeve tooth
    landing outside the clearance is indexed by the chamfers to the flank (touching, no overlap)."""
    sy_int, sy_par, bl_par = m[28], m[29], m[21]
    bl_mode, sy_phase = md[3], md[5]
    bl_ref = fs[1]
    g = sy_int[s, 0]
    sh = sy_int[s, 1]
    bj = sy_int[s, 5]
    pitch = sy_par[s, 4]
    rel = y[g] - y[sh]
    ref = math.floor(rel / pitch + 0.5) * pitch  # centre of the nearest dog gap
    b = bl_par[bj, 2]
    off = rel - ref
    if off > b:
        ref = rel - b  # the chamfers index the gear until the flanks just touch
    elif off < -b:
        ref = rel + b
    bl_ref[bj] = ref
    bl_mode[bj] = backlash_region(rel - ref, bl_par[bj, 2])
    sy_phase[s] = 3


@njit(cache=True)
def _lock(y, j, dy, mf, ft, md, fs, inp, m, sc):
    """Slip of friction row ``j`` reached zero: lock it if the holding torque fits the capacity
    (speeds set to their momentum-conserving common value), else reverse the slip."""
    inv_inertia = m[0]
    fc_body = m[24]
    fc_mode = md[4]
    fc_cap = fs[0]
    n = inv_inertia.shape[0]
    a = fc_body[j, 0]
    b = fc_body[j, 1]
    if a >= 0 and b >= 0:
        ia = 1.0 / inv_inertia[a]
        ib = 1.0 / inv_inertia[b]
        w = (ia * y[n + a] + ib * y[n + b]) / (ia + ib)
        y[n + a] = w
        y[n + b] = w
    elif a >= 0:
        y[n + a] = 0.0
    elif b >= 0:
        y[n + b] = 0.0
    fc_mode[j] = 0
    rhs(y, dy, mf, ft, md, fs, inp, m, sc)
    t = ft[j]
    if abs(t) > fc_cap[j]:
        fc_mode[j] = 1 if t > 0.0 else -1


@njit(cache=True)
def refresh_modes(y, dy, mf, ft, md, fs, inp, m, sc, step_s):
    """Start of a step of ``step_s`` (s): synchronizer phases and friction capacities from the held
    inputs ``u``, then the friction modes made consistent (slip sign; locked rows that cannot hold
    break away). A cone's axial force rises linearly over its ``cone_force_rise_s`` from the
    first step in contact (held per step)."""
    inv_inertia = m[0]
    fc_body, fc_par, fc_src, fc_sync = m[24], m[25], m[26], m[27]
    sy_int, sy_par = m[28], m[29]
    fc_mode, sy_phase = md[4], md[5]
    fc_cap = fs[0]
    sy_tc = fs[2]
    u = inp[5]
    n = inv_inertia.shape[0]
    for s in range(sy_int.shape[0]):
        g = sy_int[s, 0]
        sh = sy_int[s, 1]
        x = sy_int[s, 3] * u[sy_int[s, 2]]  # sleeve position seen from this gear (m)
        x_cone = sy_par[s, 0]
        x_dog = sy_par[s, 1]
        ph = sy_phase[s]
        was_cone = ph == 1
        if ph == 3 and x < x_dog:
            ph = 2  # dogs pulled out
        if ph >= 1 and x < x_cone:
            ph = 0  # back to neutral
        w = y[n + g] - y[n + sh]
        if ph == 0 and x >= x_cone:
            ph = 1 if w != 0.0 else 2  # cone contact; nothing to synchronize at equal speeds
        sy_phase[s] = ph
        if ph == 2 and x >= x_dog:
            _engage_dogs(y, s, md, fs, m)
        fj = sy_int[s, 4]
        if sy_phase[s] == 1:
            if not was_cone:
                sy_tc[s] = 0.0  # cone contact starts: the fork force builds up from zero
            sy_tc[s] += step_s
            rise = sy_par[s, 5]
            frac = 1.0 if rise <= 0.0 else min(1.0, sy_tc[s] / rise)
            fc_cap[fj] = frac * sy_par[s, 3]  # T_cone = mu F R / sin(alpha), F rising over cone_force_rise_s
        else:
            fc_cap[fj] = 0.0
        fc_mode[fj] = 1 if w >= 0.0 else -1  # a cone never locks: it releases (event kind 4)
    for j in range(fc_body.shape[0]):
        src = fc_src[j]
        if src == _U_BRAKE:
            fc_cap[j] = max(0.0, fc_par[j, 1] * u[_U_BRAKE])  # brake: torque per pressure * p
        elif src >= 0:
            fc_cap[j] = max(0.0, u[src] + fc_par[j, 0])  # commanded capacity + kiss-point offset
        if fc_sync[j] < 0:
            w = _spd(y, n, fc_body[j, 0]) - _spd(y, n, fc_body[j, 1])
            if w != 0.0 and fc_mode[j] != 0:
                fc_mode[j] = _sign(w)
            elif w == 0.0:
                fc_mode[j] = 0  # try to hold; released below if it cannot
    for _ in range(fc_body.shape[0] + 1):
        rhs(y, dy, mf, ft, md, fs, inp, m, sc)
        worst = -1
        excess = 0.0
        for j in range(fc_body.shape[0]):
            if fc_mode[j] == 0:
                e = abs(ft[j]) - fc_cap[j]
                if e > excess:
                    excess = e
                    worst = j
        if worst < 0:
            break
        fc_mode[worst] = 1 if ft[worst] > 0.0 else -1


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


@njit(cache=True, _nrt=False)
def _rk4(y, k1, hh, y_out, kk, yt, mfs, fts, md, fs, inp, m, sc):
    """One classical RK4 step of size hh from (y, k1 = f(y)) into y_out (kk: (4, ny) scratch;
    y_out may be y)."""
    ny = y.shape[0]
    acc = kk[3]
    for i in range(ny):
        acc[i] = k1[i]
    for stage in range(3):
        c = 0.5 * hh if stage < 2 else hh
        prev = k1 if stage == 0 else kk[stage - 1]
        for i in range(ny):
            yt[i] = y[i] + c * prev[i]
        ks = kk[stage]
        _rhs_full(yt, ks, mfs, fts, md, fs, inp, m, sc)
        w = 2.0 if stage < 2 else 1.0
        for i in range(ny):
            acc[i] += w * ks[i]
    sixth = hh / 6.0
    for i in range(ny):
        y_out[i] = y[i] + sixth * acc[i]


@njit(cache=True, _nrt=False)
def _rk4_fast(y, k1, hh, y_out, kk, yt, mfs, fts, md, fs, inp, m, sc):
    """:func:`_rk4` with ``_rhs_fast`` inlined instead of ``_rhs_full``."""
    ny = y.shape[0]
    acc = kk[3]
    for i in range(ny):
        acc[i] = k1[i]
    for stage in range(3):
        c = 0.5 * hh if stage < 2 else hh
        prev = k1 if stage == 0 else kk[stage - 1]
        for i in range(ny):
            yt[i] = y[i] + c * prev[i]
        ks = kk[stage]
        _rhs_fast(yt, ks, mfs, md, fs, inp, m)
        w = 2.0 if stage < 2 else 1.0
        for i in range(ny):
            acc[i] += w * ks[i]
    sixth = hh / 6.0
    for i in range(ny):
        y_out[i] = y[i] + sixth * acc[i]


@njit(cache=True, inline="always")
def _rk4_of(fast, y, k1, hh, y_out, kk, yt, mfs, fts, md, fs, inp, m, sc):
    """:func:`_rk4_fast` or :func:`_rk4`: two copies of one RK4 step that differ only in the
    right-hand-side body they inline (``_rhs_fast`` / ``_rhs_full``, see ``_rhs_fast``)."""
    if fast:
        _rk4_fast(y, k1, hh, y_out, kk, yt, mfs, fts, md, fs, inp, m, sc)
    else:
        _rk4(y, k1, hh, y_out, kk, yt, mfs, fts, md, fs, inp, m, sc)


@njit(cache=True, inline="always")
def _record(y, dy, mf, row, out_disp, out_vel, out_acc, out_force, mesh_body, mesh_par, n):
    for j in range(mesh_body.shape[0]):
        a = mesh_body[j, 0]
        b = mesh_body[j, 1]
        c3 = mesh_body[j, 2]
        ra = mesh_par[j, 0]
        rb = mesh_par[j, 1]
        rc = mesh_par[j, 6]
        out_disp[row, j] = ra * y[a] - rb * y[b] + rc * _ang(y, c3)
        out_vel[row, j] = ra * y[n + a] - rb * y[n + b] + rc * _spd(y, n, c3)
        out_acc[row, j] = ra * dy[n + a] - rb * dy[n + b] + rc * _spd(dy, n, c3)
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
    """Earliest mode switch in the trial step y -> y1; ev = (kind, index, new mode). Returns s or 2.

    Kinds: 0 mesh contact, 1 clutch-damper stage, 2 clutch-damper direction, 3 backlash / dog
    contact, 4 friction slip reaches zero, 5 locked friction breaks away."""
    inv_inertia = m[0]
    clutch_body, clutch_par, clutch_exact = m[3], m[4], m[5]
    mesh_body, mesh_par, mesh_exact = m[6], m[7], m[8]
    bl_body, bl_par, bl_exact, bl_sync = m[20], m[21], m[22], m[23]
    fc_body, fc_sync = m[24], m[27]
    mesh_mode, clutch_stage, clutch_dir, bl_mode, fc_mode, sy_phase = md
    fc_cap = fs[0]
    bl_ref = fs[1]
    n = inv_inertia.shape[0]
    best = 2.0
    for j in range(mesh_body.shape[0]):
        if not mesh_exact[j]:
            continue
        a = mesh_body[j, 0]
        b = mesh_body[j, 1]
        c3 = mesh_body[j, 2]
        ra = mesh_par[j, 0]
        rb = mesh_par[j, 1]
        rc = mesh_par[j, 6]
        xb = mesh_par[j, 4]
        d1 = ra * y1[a] - rb * y1[b] + rc * _ang(y1, c3)
        r = backlash_region(d1, xb)
        mode = mesh_mode[j]
        if r == mode:
            continue
        g0 = ra * y[a] - rb * y[b] + rc * _ang(y, c3)
        v0 = (ra * y[n + a] - rb * y[n + b] + rc * _spd(y, n, c3)) * rem
        v1 = (ra * y1[n + a] - rb * y1[n + b] + rc * _spd(y1, n, c3)) * rem
        s = _contact_root(g0, v0, d1, v1, xb, mode, r)
        if s < best:
            best = s
            ev[0] = 0
            ev[1] = j
            ev[2] = mode + (1 if r > mode else -1)
    for j in range(clutch_body.shape[0]):
        if not clutch_exact[j]:
            continue
        a = clutch_body[j, 0]
        b = clutch_body[j, 1]
        phi = clutch_par[j, 2]
        d1 = y1[a] - y1[b]
        r = clutch_stage_region(d1, phi)
        mode = clutch_stage[j]
        if r != mode:
            s = _contact_root(y[a] - y[b], (y[n + a] - y[n + b]) * rem, d1, (y1[n + a] - y1[n + b]) * rem, phi, mode, r)
            if s < best:
                best = s
                ev[0] = 1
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
                ev[0] = 2
                ev[1] = j
                ev[2] = rd
    for j in range(bl_body.shape[0]):
        sy = bl_sync[j]
        if (sy >= 0 and sy_phase[sy] != 3) or not bl_exact[j]:
            continue
        a = bl_body[j, 0]
        b = bl_body[j, 1]
        xb = bl_par[j, 2]
        d1 = y1[a] - y1[b] - bl_ref[j]
        r = backlash_region(d1, xb)
        mode = bl_mode[j]
        if r == mode:
            continue
        g0 = y[a] - y[b] - bl_ref[j]
        s = _contact_root(g0, (y[n + a] - y[n + b]) * rem, d1, (y1[n + a] - y1[n + b]) * rem, xb, mode, r)
        if s < best:
            best = s
            ev[0] = 3
            ev[1] = j
            ev[2] = mode + (1 if r > mode else -1)
    for j in range(fc_body.shape[0]):
        mode = fc_mode[j]
        sy = fc_sync[j]
        cap = fc_cap[j]
        a = fc_body[j, 0]
        b = fc_body[j, 1]
        if mode != 0:
            if sy >= 0:
                if sy_phase[sy] != 1:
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
                ev[0] = 4
                ev[1] = j
                ev[2] = 0
        else:
            t1 = abs(ft1[j])
            if t1 <= cap:
                continue
            t0 = abs(ft0[j])
            s = (cap - t0) / (t1 - t0) if (t0 < cap and t1 > t0) else 0.0
            if s < best:
                best = s
                ev[0] = 5
                ev[1] = j
                ev[2] = 1 if ft1[j] > 0.0 else -1
    return best


@njit(cache=True)
def _apply_event(y, ev, k1, mf0, ft0, md, fs, inp, m, sc):
    """Switch the mode named by ``ev`` at state ``y``."""
    sy_int, sy_par = m[28], m[29]
    fc_sync = m[27]
    mesh_mode, clutch_stage, clutch_dir, bl_mode, fc_mode, sy_phase = md
    fc_cap = fs[0]
    u = inp[5]
    kind = ev[0]
    j = ev[1]
    if kind == 0:
        mesh_mode[j] = ev[2]
    elif kind == 1:
        clutch_stage[j] = ev[2]
    elif kind == 2:
        clutch_dir[j] = ev[2]
    elif kind == 3:
        bl_mode[j] = ev[2]
    elif kind == 4:
        s = fc_sync[j]
        if s >= 0:  # speeds matched: the blocker ring releases the sleeve, the cone opens
            sy_phase[s] = 2
            fc_cap[j] = 0.0
            fc_mode[j] = -fc_mode[j]
            if sy_int[s, 3] * u[sy_int[s, 2]] >= sy_par[s, 1]:
                _engage_dogs(y, s, md, fs, m)
        else:
            _lock(y, j, k1, mf0, ft0, md, fs, inp, m, sc)
    else:
        fc_mode[j] = ev[2]


@njit(cache=True)
def advance(y, md, fs, n_sub, h, sub_per_sample, inp, m, sc, out_disp, out_vel, out_acc, out_force, ev_count):
    """Integrate one exchange step of ``n_sub`` RK4 substeps of ``h`` (s), in place on ``y``.

    Starts with :func:`refresh_modes` (the step's inputs ``inp``). Mesh sample ``q`` (rows of the
    ``out_*`` buffers, shape (n_sub // sub_per_sample, n_meshes)) is taken at the start of substep
    ``q * sub_per_sample``, i.e. at ``t_step_start + q * sample_period``. The modes in ``md`` and the
    element states in ``fs`` are updated in place. Returns the number of mode switches located;
    ``ev_count`` (int64, 7) accumulates them by kind (``_find_event``; index 6: substeps that hit
    ``MAX_EVENTS``).
    """
    inv_inertia = m[0]
    clutch_exact = m[5]
    mesh_body = m[6]
    mesh_exact = m[8]
    bl_exact = m[22]
    fc_body = m[24]
    n = inv_inertia.shape[0]
    ny = 2 * n
    nm = mesh_body.shape[0]
    nf = fc_body.shape[0]
    work = np.empty((8, ny))
    mfw = np.empty((3, max(nm, 1)))
    ftw = np.zeros((3, max(nf, 1)))
    ev = np.zeros(3, dtype=np.int64)
    refresh_modes(y, work[0], mfw[0], ftw[0], md, fs, inp, m, sc, n_sub * h)
    # no friction rows, nl elements, carriers or oil films: _rhs_fast
    fast = nf == 0 and m[17].shape[0] == 0 and m[30][:, 0].sum() == 0.0
    for j in range(nm):
        if mesh_body[j, 2] >= 0:
            fast = False
    exact = not fast
    for j in range(nm):
        if mesh_exact[j]:
            exact = True
    for j in range(clutch_exact.shape[0]):
        if clutch_exact[j]:
            exact = True
    for j in range(bl_exact.shape[0]):
        if bl_exact[j]:
            exact = True
    return _integrate(y, md, fs, n_sub, h, sub_per_sample, inp, m, sc, out_disp, out_vel, out_acc, out_force,
                      ev_count, fast, exact, work, mfw, ftw, ev)


@njit(cache=True, _nrt=False)
def _integrate(y, md, fs, n_sub, h, sub_per_sample, inp, m, sc, out_disp, out_vel, out_acc, out_force, ev_count,
               fast, exact, work, mfw, ftw, ev):
    """The substep loop of :func:`advance` on its scratch arrays (``work`` (8, ny), ``mfw`` (3, meshes),
    ``ftw`` (3, friction rows), ``ev`` (3,)). Compiled without numba's reference counting
    (``_nrt=False``: it allocates nothing): with it, the array arguments of the three calls per
    substep cost more reference-count updates than the right-hand side itself (perf, seed 004 model:
    advance 164 -> 73 us per 1 ms step of 100 substeps; dct_upshift_1_to_4 integrator alone
    real-time factor 1.56 -> 5.76)."""
    inv_inertia = m[0]
    mesh_body = m[6]
    mesh_par = m[7]
    fc_body = m[24]
    n = inv_inertia.shape[0]
    ny = 2 * n
    nm = mesh_body.shape[0]
    nf = fc_body.shape[0]
    k1 = work[0]
    k2 = work[1]
    k3 = work[2]
    k4 = work[4]
    kk = work[1:5]  # k2, k3, k4 and the RK4 accumulator of _rk4
    yt = work[5]
    y1 = work[6]
    f1 = work[7]
    mf0 = mfw[0]
    mf1 = mfw[1]
    mfs = mfw[2]
    ft0 = ftw[0]
    ft1 = ftw[1]
    fts = ftw[2]
    n_events = 0
    if not exact:
        # plain RK4; the four stages share one inlined copy of the right-hand side
        acc4 = k4
        for i in range(n_sub):
            for stage in range(4):
                if stage == 0:
                    for q in range(ny):
                        yt[q] = y[q]
                    ks = k1
                else:
                    c = 0.5 * h if stage < 3 else h
                    prev = k1 if stage == 1 else (k2 if stage == 2 else k3)
                    for q in range(ny):
                        yt[q] = y[q] + c * prev[q]
                    ks = k2 if stage == 1 else (k3 if stage == 2 else y1)
                _rhs_fast(yt, ks, mf0 if stage == 0 else mfs, md, fs, inp, m)
                if stage == 0:
                    if i % sub_per_sample == 0:
                        _record(y, k1, mf0, i // sub_per_sample, out_disp, out_vel, out_acc, out_force,
                                mesh_body, mesh_par, n)  # fmt: skip
                    for q in range(ny):
                        acc4[q] = k1[q]
                else:
                    w = 2.0 if stage < 3 else 1.0
                    for q in range(ny):
                        acc4[q] += w * ks[q]
            sixth = h / 6.0
            for q in range(ny):
                y[q] += sixth * acc4[q]
        return 0
    _rhs_of(fast, y, k1, mf0, ft0, md, fs, inp, m, sc)
    for i in range(n_sub):
        if i % sub_per_sample == 0:
            _record(y, k1, mf0, i // sub_per_sample, out_disp, out_vel, out_acc, out_force, mesh_body, mesh_par, n)
        rem = h
        nev = 0
        while True:
            _rk4_of(fast, y, k1, rem, y1, kk, yt, mfs, fts, md, fs, inp, m, sc)
            _rhs_of(fast, y1, f1, mf1, ft1, md, fs, inp, m, sc)
            s = _find_event(y, k1, ft0, y1, f1, ft1, rem, md, fs, m, ev)
            if s > 1.5 or nev >= MAX_EVENTS:
                for q in range(ny):
                    y[q] = y1[q]
                if s <= 1.5:  # too many switches in one substep: accept the end state's modes
                    ev_count[6] += 1
                    init_modes(y, md, fs, m)
                    _rhs_of(fast, y, k1, mf0, ft0, md, fs, inp, m, sc)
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
                _rk4_of(fast, y, k1, hs, y, kk, yt, mfs, fts, md, fs, inp, m, sc)
            _apply_event(y, ev, k1, mf0, ft0, md, fs, inp, m, sc)
            ev_count[ev[0]] += 1
            nev += 1
            n_events += 1
            rem -= hs
            _rhs_of(fast, y, k1, mf0, ft0, md, fs, inp, m, sc)
            if rem <= 1e-12 * h:
                break
    return n_events


@njit(cache=True)
def coupling_outputs(y, md, fs, inp, m, sc, coupling_kind, coupling_local, pl_range, out_torque, out_loss):
    """Transmitted torque T (N m) and loss power (W) of every coupling at state ``y`` (model order).

    Signs per docs/internal_api.md: T = -tau_a (mesh: r_a*F; drag/load: torque taken from the body;
    planetary set: torque on the sun; synchronizer: cone + dog torque from the gear to the shaft).
    """
    inv_inertia = m[0]
    shaft_body, shaft_par = m[1], m[2]
    clutch_body, clutch_par, clutch_exact = m[3], m[4], m[5]
    mesh_body, mesh_par, mesh_exact = m[6], m[7], m[8]
    drag_body, drag_par, reldrag_body, reldrag_par, load_body, load_par = m[11], m[12], m[13], m[14], m[15], m[16]
    nl_kind, nl_body, nl_par = m[17], m[18], m[19]
    bl_body, bl_par, bl_exact, bl_sync = m[20], m[21], m[22], m[23]
    fc_body = m[24]
    sy_int = m[28]
    mesh_oil = m[30]
    mesh_mode, clutch_stage, clutch_dir, bl_mode, _, sy_phase = md
    bl_ref = fs[1]
    u = inp[5]
    n = inv_inertia.shape[0]
    dy = np.empty(2 * n)
    mf = np.empty(max(mesh_body.shape[0], 1))
    ft = np.zeros(max(fc_body.shape[0], 1))
    rhs(y, dy, mf, ft, md, fs, inp, m, sc)
    for c in range(coupling_kind.shape[0]):
        kind = coupling_kind[c]
        j = coupling_local[c]
        if kind == 0:
            a = shaft_body[j, 0]
            b = shaft_body[j, 1]
            dv = y[n + a] - y[n + b]
            out_torque[c] = shaft_torque(y[a] - y[b], dv, shaft_par[j, 0], shaft_par[j, 1])
            out_loss[c] = shaft_par[j, 1] * dv * dv
        elif kind == 1:
            a = clutch_body[j, 0]
            b = clutch_body[j, 1]
            d = y[a] - y[b]
            dv = y[n + a] - y[n + b]
            if clutch_exact[j]:
                t, t2 = clutch_torque_exact(
                    d, clutch_par[j, 0], clutch_par[j, 1], clutch_par[j, 2], clutch_par[j, 3], clutch_par[j, 4],
                    clutch_stage[j], clutch_dir[j],
                )  # fmt: skip
            else:
                t, t2 = clutch_torque_smoothed(
                    d, dv, clutch_par[j, 0], clutch_par[j, 1], clutch_par[j, 2], clutch_par[j, 3], clutch_par[j, 4],
                    clutch_par[j, 5], clutch_par[j, 6],
                )  # fmt: skip
            out_torque[c] = t
            out_loss[c] = t2 * dv  # friction part only (clutch_damper.py)
        elif kind == 2 or kind == 10:
            j0 = j if kind == 2 else pl_range[j, 0]
            j1 = j0 + 1 if kind == 2 else j0 + pl_range[j, 1]
            tq = 0.0
            loss = 0.0
            for q in range(j0, j1):
                a = mesh_body[q, 0]
                b = mesh_body[q, 1]
                c3 = mesh_body[q, 2]
                ra = mesh_par[q, 0]
                dd = ra * y[n + a] - mesh_par[q, 1] * y[n + b] + mesh_par[q, 6] * _spd(y, n, c3)
                d = ra * y[a] - mesh_par[q, 1] * y[b] + mesh_par[q, 6] * _ang(y, c3)
                if mesh_exact[q]:
                    _, hc = backlash_exact(d, mesh_par[q, 4], mesh_mode[q])
                else:
                    _, hc = backlash_smoothed(d, mesh_par[q, 4], mesh_par[q, 5])
                if kind == 2 or (q - j0) % 2 == 0:  # planetary: the sun meshes (even rows)
                    tq += ra * mf[q]
                loss += mesh_par[q, 3] * dd * dd * _damping_weight(hc, mesh_par[q, 7])
                if mesh_oil[q, 0] > 0.0:
                    loss += oil_film_force_loss(d, dd, mesh_par[q, 4], mesh_oil[q, 1], mesh_oil[q, 2], mesh_oil[q, 3])[1]
            out_torque[c] = tq
            out_loss[c] = loss
        elif kind == 3:
            i = drag_body[j]
            out_torque[c] = drag_par[j] * y[n + i]
            out_loss[c] = drag_par[j] * y[n + i] * y[n + i]
        elif kind == 4:
            a = reldrag_body[j, 0]
            b = reldrag_body[j, 1]
            dv = y[n + a] - y[n + b]
            out_torque[c] = reldrag_par[j] * dv
            out_loss[c] = reldrag_par[j] * dv * dv
        elif kind == 5:
            i = load_body[j]
            t = load_par[j, 0] + load_par[j, 1] * y[n + i]
            out_torque[c] = t
            out_loss[c] = t * y[n + i]
        elif kind == 6:
            a = nl_body[j, 0]
            b = nl_body[j, 1]
            t, loss = nl_torque(nl_kind[j], _ang(y, a) - _ang(y, b), _spd(y, n, a), _spd(y, n, b), nl_par[j], u)
            out_torque[c] = t
            out_loss[c] = loss
        elif kind == 7 or kind == 9:
            tq = 0.0
            loss = 0.0
            bj = j if kind == 7 else sy_int[j, 5]
            if kind == 9:
                fj = sy_int[j, 4]
                w = y[n + fc_body[fj, 0]] - y[n + fc_body[fj, 1]]
                tq += ft[fj]
                loss += ft[fj] * w
            sy = bl_sync[bj]
            if sy < 0 or sy_phase[sy] == 3:
                a = bl_body[bj, 0]
                b = bl_body[bj, 1]
                d = y[a] - y[b] - bl_ref[bj]
                dd = y[n + a] - y[n + b]
                if bl_exact[bj]:
                    f, hc = backlash_exact(d, bl_par[bj, 2], bl_mode[bj])
                else:
                    f, hc = backlash_smoothed(d, bl_par[bj, 2], bl_par[bj, 3])
                hd = _damping_weight(hc, bl_par[bj, 4])
                tq += bl_par[bj, 0] * f + bl_par[bj, 1] * dd * hd
                loss += bl_par[bj, 1] * dd * dd * hd
            out_torque[c] = tq
            out_loss[c] = loss
        else:  # friction clutch / brake
            a = fc_body[j, 0]
            b = fc_body[j, 1]
            out_torque[c] = ft[j]
            out_loss[c] = ft[j] * (_spd(y, n, a) - _spd(y, n, b))
