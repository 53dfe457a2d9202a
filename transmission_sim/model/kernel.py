"""Numba kernels: right-hand side, fixed-step RK4 and one exchange step (:func:`advance`).

Pure functions over the flat arrays of :class:`~transmission_sim.model.compile.CompiledModel`
(passed as the tuple ``m = cm.kernel_args()``); no globals, no allocation inside the substep loop.

State ``y = [theta_0 .. theta_{n-1}, omega_0 .. omega_{n-1}]`` (rad, rad/s), model body order.
Equations of motion: ``I_i * domega_i/dt = sum of element torques on i`` (004 eq. 15-20), with the
engine torque on the engine body evaluated at every RK4 stage against that body's own angle::

    T_E = T_m + sum_j A_j * sin(order_j * theta_engine + phase_j)        (004 eq. 21)

The right-hand side is autonomous (time enters only through the angles), so RK4 needs no time.

Exact contact / stage forms (meshes with ``contact: exact``, clutch dampers with ``form: exact``):
the piecewise state of each such element (mesh contact -1/0/+1, clutch stage -1/0/+1, clutch
direction sign(ddelta)) is a *mode* frozen during an RK4 step, so every RK4 stage sees one smooth
branch. After a trial step the mode implied by the end state is compared with the frozen mode;
on a mismatch the crossing of the switching function (``|delta| - x_b``, ``|delta_1| - phi``, or
``ddelta_1``) is located on the cubic Hermite interpolant of the trial step (state and derivative at
both ends, earliest crossing first), the step is redone from the start up to that instant in the
old mode, the mode is switched, and the rest of the substep is integrated in the new mode (at most
``MAX_EVENTS`` switches per substep; beyond that the end state's modes are accepted, which only
happens in sticking chatter of an exact clutch hysteresis). Two crossings inside one trial step
(in and out again within one substep) are not detected.

Numba cache caveat: ``cache=True`` keys the cache on this file only. ``tools/ros_env.sh`` (and so
every make target) points NUMBA_CACHE_DIR at a directory keyed on a hash of all of model/, so an
edit of an element's force law gets a fresh cache; outside it, after editing ``elements/*.py``
delete the cache directory (numba does not
track that dependency).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .elements.clutch_damper import clutch_stage_region, clutch_torque_exact, clutch_torque_smoothed
from .elements.gear_mesh import backlash_exact, backlash_region, backlash_smoothed, mesh_stiffness
from .elements.shaft import shaft_torque

__all__ = ["MAX_EVENTS", "advance", "coupling_outputs", "init_modes", "rhs"]

MAX_EVENTS = 8


@njit(cache=True)
def rhs(y, dy, mesh_force, mesh_mode, clutch_stage, clutch_dir, eng_body, eng_mean, eng_order, eng_amp, eng_phase, m):
    """dy = f(y); also writes the mesh force F (N) of every mesh into ``mesh_force``."""
    _rhs(y, dy, mesh_force, mesh_mode, clutch_stage, clutch_dir, eng_body, eng_mean, eng_order, eng_amp, eng_phase, m)


@njit(cache=True, inline="always")
def _rhs(y, dy, mesh_force, mesh_mode, clutch_stage, clutch_dir, eng_body, eng_mean, eng_order, eng_amp, eng_phase, m):
    """Body of :func:`rhs`, inlined at its (few) call sites: the call overhead of the model tuple
    is larger than the right-hand side itself."""
    (
        inv_inertia,
        shaft_body,
        shaft_par,
        clutch_body,
        clutch_par,
        clutch_exact,
        mesh_body,
        mesh_par,
        mesh_exact,
        mesh_harm,
        mesh_harm_start,
        drag_body,
        drag_par,
        reldrag_body,
        reldrag_par,
        load_body,
        load_par,
    ) = m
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
                d,
                clutch_par[j, 0],
                clutch_par[j, 1],
                clutch_par[j, 2],
                clutch_par[j, 3],
                clutch_par[j, 4],
                clutch_stage[j],
                clutch_dir[j],
            )
        else:
            t, _ = clutch_torque_smoothed(
                d,
                y[n + a] - y[n + b],
                clutch_par[j, 0],
                clutch_par[j, 1],
                clutch_par[j, 2],
                clutch_par[j, 3],
                clutch_par[j, 4],
                clutch_par[j, 5],
                clutch_par[j, 6],
            )
        dy[n + a] -= t  # 004 eq. 15
        dy[n + b] += t  # 004 eq. 16
    # gear meshes
    for j in range(mesh_body.shape[0]):
        a = mesh_body[j, 0]
        b = mesh_body[j, 1]
        ra = mesh_par[j, 0]
        rb = mesh_par[j, 1]
        d = ra * y[a] - rb * y[b]  # 004 delta_3..5 (own positive directions)
        dd = ra * y[n + a] - rb * y[n + b]
        i0 = mesh_harm_start[j]
        i1 = mesh_harm_start[j + 1]
        k = mesh_par[j, 2]
        if i1 > i0:
            k = mesh_stiffness(y[a], k, mesh_harm, i0, i1)  # 003 eq. 4
        if mesh_exact[j]:
            f, hc = backlash_exact(d, mesh_par[j, 4], mesh_mode[j])  # 004 eq. 13
        else:
            f, hc = backlash_smoothed(d, mesh_par[j, 4], mesh_par[j, 5])  # 004 eq. 14
        force = k * f + mesh_par[j, 3] * dd * hc  # F = k f + c ddelta (in contact)
        mesh_force[j] = force
        dy[n + a] -= ra * force  # 004 eq. 17: tau_a = -r_a F
        dy[n + b] += rb * force  # 004 eq. 18: tau_b = +r_b F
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
    for i in range(n):
        dy[n + i] *= inv_inertia[i]


@njit(cache=True)
def init_modes(y, mesh_mode, clutch_stage, clutch_dir, m):
    """Set the exact-form modes from the regions the state ``y`` lies in."""
    inv_inertia = m[0]
    clutch_body = m[3]
    clutch_par = m[4]
    mesh_body = m[6]
    mesh_par = m[7]
    n = inv_inertia.shape[0]
    for j in range(mesh_body.shape[0]):
        a = mesh_body[j, 0]
        b = mesh_body[j, 1]
        mesh_mode[j] = backlash_region(mesh_par[j, 0] * y[a] - mesh_par[j, 1] * y[b], mesh_par[j, 4])
    for j in range(clutch_body.shape[0]):
        a = clutch_body[j, 0]
        b = clutch_body[j, 1]
        clutch_stage[j] = clutch_stage_region(y[a] - y[b], clutch_par[j, 2])
        dv = y[n + a] - y[n + b]
        clutch_dir[j] = 1 if dv > 0.0 else (-1 if dv < 0.0 else 0)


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


@njit(cache=True)
def _rk4(y, k1, hh, y_out, kk, yt, mfs, mesh_mode, clutch_stage, clutch_dir, eb, em, eo, ea, ep, m):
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
        _rhs(yt, ks, mfs, mesh_mode, clutch_stage, clutch_dir, eb, em, eo, ea, ep, m)
        w = 2.0 if stage < 2 else 1.0
        for i in range(ny):
            acc[i] += w * ks[i]
    sixth = hh / 6.0
    for i in range(ny):
        y_out[i] = y[i] + sixth * acc[i]


@njit(cache=True, inline="always")
def _record(y, dy, mf, row, out_disp, out_vel, out_acc, out_force, mesh_body, mesh_par, n):
    for j in range(mesh_body.shape[0]):
        a = mesh_body[j, 0]
        b = mesh_body[j, 1]
        ra = mesh_par[j, 0]
        rb = mesh_par[j, 1]
        out_disp[row, j] = ra * y[a] - rb * y[b]
        out_vel[row, j] = ra * y[n + a] - rb * y[n + b]
        out_acc[row, j] = ra * dy[n + a] - rb * dy[n + b]
        out_force[row, j] = mf[j]


@njit(cache=True)
def _find_event(y, f0, y1, f1, rem, mesh_mode, clutch_stage, clutch_dir, m, ev):
    """Earliest mode switch in the trial step y -> y1; ev = (kind, index, new mode). Returns s or 2."""
    inv_inertia = m[0]
    clutch_body = m[3]
    clutch_par = m[4]
    clutch_exact = m[5]
    mesh_body = m[6]
    mesh_par = m[7]
    mesh_exact = m[8]
    n = inv_inertia.shape[0]
    best = 2.0
    for j in range(mesh_body.shape[0]):
        if not mesh_exact[j]:
            continue
        a = mesh_body[j, 0]
        b = mesh_body[j, 1]
        ra = mesh_par[j, 0]
        rb = mesh_par[j, 1]
        xb = mesh_par[j, 4]
        d1 = ra * y1[a] - rb * y1[b]
        r = backlash_region(d1, xb)
        mode = mesh_mode[j]
        if r == mode:
            continue
        if mode > 0:
            bnd = xb
        elif mode < 0:
            bnd = -xb
        else:
            bnd = xb if r > 0 else -xb
        g0 = ra * y[a] - rb * y[b] - bnd
        v0 = (ra * y[n + a] - rb * y[n + b]) * rem
        v1 = (ra * y1[n + a] - rb * y1[n + b]) * rem
        s = hermite_root(g0, v0, d1 - bnd, v1)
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
            if mode > 0:
                bnd = phi
            elif mode < 0:
                bnd = -phi
            else:
                bnd = phi if r > 0 else -phi
            g0 = y[a] - y[b] - bnd
            v0 = (y[n + a] - y[n + b]) * rem
            v1 = (y1[n + a] - y1[n + b]) * rem
            s = hermite_root(g0, v0, d1 - bnd, v1)
            if s < best:
                best = s
                ev[0] = 1
                ev[1] = j
                ev[2] = mode + (1 if r > mode else -1)
        dv1 = y1[n + a] - y1[n + b]
        rd = 1 if dv1 > 0.0 else (-1 if dv1 < 0.0 else 0)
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
    return best


@njit(cache=True)
def advance(
    y,
    mesh_mode,
    clutch_stage,
    clutch_dir,
    n_sub,
    h,
    sub_per_sample,
    eng_body,
    eng_mean,
    eng_order,
    eng_amp,
    eng_phase,
    m,
    out_disp,
    out_vel,
    out_acc,
    out_force,
):
    """Integrate one exchange step of ``n_sub`` RK4 substeps of ``h`` (s), in place on ``y``.

    Mesh sample ``q`` (rows of the ``out_*`` buffers, shape (n_sub // sub_per_sample, n_meshes)) is
    taken at the start of substep ``q * sub_per_sample``, i.e. at ``t_step_start + q * sample_period``.
    The modes of exact-form elements are carried in ``mesh_mode`` / ``clutch_stage`` /
    ``clutch_dir`` (updated in place). Returns the number of mode switches located.
    """
    inv_inertia = m[0]
    clutch_exact = m[5]
    mesh_body = m[6]
    mesh_par = m[7]
    mesh_exact = m[8]
    n = inv_inertia.shape[0]
    ny = 2 * n
    nm = mesh_body.shape[0]
    work = np.empty((8, ny))
    k1 = work[0]
    k2 = work[1]
    k3 = work[2]
    k4 = work[4]
    kk = work[1:5]  # k2, k3, k4 and the RK4 accumulator of _rk4
    yt = work[5]
    y1 = work[6]
    f1 = work[7]
    mfw = np.empty((3, max(nm, 1)))
    mf0 = mfw[0]
    mf1 = mfw[1]
    mfs = mfw[2]
    ev = np.zeros(3, dtype=np.int64)
    exact = False
    for j in range(nm):
        if mesh_exact[j]:
            exact = True
    for j in range(clutch_exact.shape[0]):
        if clutch_exact[j]:
            exact = True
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
                _rhs(yt, ks, mf0 if stage == 0 else mfs, mesh_mode, clutch_stage, clutch_dir,
                     eng_body, eng_mean, eng_order, eng_amp, eng_phase, m)  # fmt: skip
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
    rhs(y, k1, mf0, mesh_mode, clutch_stage, clutch_dir, eng_body, eng_mean, eng_order, eng_amp, eng_phase, m)
    for i in range(n_sub):
        if i % sub_per_sample == 0:
            _record(y, k1, mf0, i // sub_per_sample, out_disp, out_vel, out_acc, out_force, mesh_body, mesh_par, n)
        rem = h
        nev = 0
        while True:
            _rk4(y, k1, rem, y1, kk, yt, mfs, mesh_mode, clutch_stage, clutch_dir,
                 eng_body, eng_mean, eng_order, eng_amp, eng_phase, m)  # fmt: skip
            rhs(y1, f1, mf1, mesh_mode, clutch_stage, clutch_dir, eng_body, eng_mean, eng_order, eng_amp, eng_phase, m)
            s = _find_event(y, k1, y1, f1, rem, mesh_mode, clutch_stage, clutch_dir, m, ev)
            if s > 1.5 or nev >= MAX_EVENTS:
                for q in range(ny):
                    y[q] = y1[q]
                if s <= 1.5:  # too many switches in one substep: accept the end state's modes
                    init_modes(y, mesh_mode, clutch_stage, clutch_dir, m)
                    rhs(y, k1, mf0, mesh_mode, clutch_stage, clutch_dir,
                        eng_body, eng_mean, eng_order, eng_amp, eng_phase, m)  # fmt: skip
                else:
                    for q in range(ny):
                        k1[q] = f1[q]
                    for q in range(nm):
                        mf0[q] = mf1[q]
                break
            hs = s * rem
            if hs > 0.0:
                _rk4(y, k1, hs, y, kk, yt, mfs, mesh_mode, clutch_stage, clutch_dir,
                     eng_body, eng_mean, eng_order, eng_amp, eng_phase, m)  # fmt: skip
            if ev[0] == 0:
                mesh_mode[ev[1]] = ev[2]
            elif ev[0] == 1:
                clutch_stage[ev[1]] = ev[2]
            else:
                clutch_dir[ev[1]] = ev[2]
            nev += 1
            n_events += 1
            rem -= hs
            rhs(y, k1, mf0, mesh_mode, clutch_stage, clutch_dir, eng_body, eng_mean, eng_order, eng_amp, eng_phase, m)
            if rem <= 1e-12 * h:
                break
    return n_events


@njit(cache=True)
def coupling_outputs(y, mesh_mode, clutch_stage, clutch_dir, coupling_kind, coupling_local, m, out_torque, out_loss):
    """Transmitted torque T (N m) and loss power (W) of every coupling at state ``y`` (model order).

    Signs per docs/internal_api.md: T = -tau_a (mesh: r_a*F; drag/load: torque taken from the body).
    """
    (
        inv_inertia,
        shaft_body,
        shaft_par,
        clutch_body,
        clutch_par,
        clutch_exact,
        mesh_body,
        mesh_par,
        mesh_exact,
        mesh_harm,
        mesh_harm_start,
        drag_body,
        drag_par,
        reldrag_body,
        reldrag_par,
        load_body,
        load_par,
    ) = m
    n = inv_inertia.shape[0]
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
        elif kind == 2:
            a = mesh_body[j, 0]
            b = mesh_body[j, 1]
            ra = mesh_par[j, 0]
            rb = mesh_par[j, 1]
            d = ra * y[a] - rb * y[b]
            dd = ra * y[n + a] - rb * y[n + b]
            k = mesh_stiffness(y[a], mesh_par[j, 2], mesh_harm, mesh_harm_start[j], mesh_harm_start[j + 1])
            if mesh_exact[j]:
                f, hc = backlash_exact(d, mesh_par[j, 4], mesh_mode[j])
            else:
                f, hc = backlash_smoothed(d, mesh_par[j, 4], mesh_par[j, 5])
            out_torque[c] = ra * (k * f + mesh_par[j, 3] * dd * hc)
            out_loss[c] = mesh_par[j, 3] * dd * dd * hc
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
        else:
            i = load_body[j]
            t = load_par[j, 0] + load_par[j, 1] * y[n + i]
            out_torque[c] = t
            out_loss[c] = t * y[n + i]
