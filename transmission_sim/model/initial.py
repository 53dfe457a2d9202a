"""Initial state at the mean operating condition.

Speeds: every body turns at ``speed(engine body) * ratio_i / ratio_engine`` (rigid ratios from the
meshes, ``kinematics.py``), so every mesh, shaft and clutch has zero relative velocity.

Shifting drivelines (friction clutches, synchronizers, planetary sets, nl elements) start with
zero deflections and the speeds of :func:`~transmission_sim.model.kinematics.constrained_speeds`
(the elements closed at the start tie the speeds; free bodies can be pinned), i.e.
``static_equilibrium: false`` is required for them.

Deflections: static torque balance under the mean torques evaluated at those speeds: engine mean
torque T_m on the engine body, drags ``-c*omega_i``, relative drags ``-c*(omega_a - omega_b)``,
loads ``-(T_L + c*omega)``; harmonics are left out. In seed 004 nothing else loads the driveline,
so T_m balances the drags only if chosen so. If the mean torques do not balance, the whole
driveline accelerates uniformly; then the balance is solved in that accelerating frame: body i
carries the extra inertial torque ``-I_i * ratio_i * alpha`` with the common acceleration (virtual
work along the rigid mode)::

    alpha = sum_i ratio_i * T_i  /  sum_i I_i * ratio_i**2       (rad/s^2 of a ratio-1 body)

The balance is solved exactly on the spanning tree of deflection couplings (shafts, clutch
dampers, meshes) rooted at the engine body: leaves first, each coupling carries what its subtree
needs, and its deflection comes from inverting its own torque law (shaft: linear; clutch damper:
``T_c(d, ddelta = 0)``, eq. 10-12 of 004; mesh: ``k_m * f(delta) = F``, eq. 13 / 14, mean stiffness).
A mesh carrying zero force sits at the centre of its backlash (delta = 0). Closed loops of
deflection couplings are not supported (ModelError; use ``static_equilibrium: false``).
"""

from __future__ import annotations

from collections import deque

import numpy as np
from scipy.optimize import brentq

from .compile import CompiledModel
from .elements import (
    NL_TYPES,
    ClutchDamper,
    Drag,
    FrictionClutch,
    GearMesh,
    LoadTorque,
    PlanetarySet,
    RelativeDrag,
    Shaft,
    Synchronizer,
    TorsionalBacklash,
    ViscousLoad,
)
from .elements.clutch_damper import CD_H1, CD_H2, CD_K1, CD_K2, CD_PHI, CD_SIGMA, CD_SIGMA_V, clutch_damper_law, clutch_stage_region
from .elements.gear_mesh import MESH_C, MESH_DAMP_ALWAYS, MESH_K, MESH_SIGMA, MESH_XB, backlash_region, clearance_law
from .elements.torsional_backlash import BL_C, BL_DAMP_ALWAYS, BL_K, BL_SIGMA, BL_XB
from .errors import ModelError
from .kinematics import constrained_speeds
from .signals import InitialState

__all__ = ["initial_state", "mean_torques"]


def mean_torques(cm: CompiledModel, engine_body: str, mean_torque_nm: float, speed_rad_s: np.ndarray) -> np.ndarray:
    """External mean torque on every body (N m) at the given speeds (engine, drags, loads)."""
    model = cm.model
    idx = {n: i for i, n in enumerate(cm.body_names)}
    t = np.zeros(cm.n_bodies)
    t[idx[engine_body]] += mean_torque_nm
    for c in model.couplings:
        if isinstance(c, Drag):
            t[idx[c.body]] -= c.coefficient_nms_rad * speed_rad_s[idx[c.body]]  # 004 eq. 22
        elif isinstance(c, RelativeDrag):
            a, b = idx[c.body_a], idx[c.body_b]
            td = c.coefficient_nms_rad * (speed_rad_s[a] - speed_rad_s[b])  # 004 eq. 23
            t[a] -= td
            t[b] += td
        elif isinstance(c, LoadTorque):
            t[idx[c.body]] -= c.torque_nm
        elif isinstance(c, ViscousLoad):
            t[idx[c.body]] -= c.coefficient_nms_rad * speed_rad_s[idx[c.body]]
    return t


def _invert(fun, target: float, scale: float) -> float:
    """Root of fun(x) = target for a monotone increasing fun, bracketed by expansion."""
    lo, hi = -scale, scale
    for _ in range(200):
        if fun(lo) <= target <= fun(hi):
            break
        lo, hi = 2 * lo, 2 * hi
    else:  # pragma: no cover
        raise ValueError("no bracket")
    return float(brentq(lambda x: fun(x) - target, lo, hi, xtol=1e-18, rtol=1e-14, maxiter=500))


def _deflection(c, cm: CompiledModel, transmitted: float) -> float:
    """Deflection (rad for torsional, m for a mesh) at which coupling ``c`` carries ``transmitted``
    (transmitted torque T for shaft / clutch damper, mesh force F for a mesh)."""
    jc = cm.coupling_names.index(c.name)
    if isinstance(c, TorsionalBacklash):
        j = int(cm.coupling_local[jc])
        p_bl = [float(x) for x in cm.bl_par[j]]
        xb = float(p_bl[BL_XB])
        if transmitted == 0.0:
            return 0.0
        if p_bl[BL_K] == 0.0:
            raise ModelError(cm.model.source_path, f"couplings[{jc}]", "zero-stiffness backlash cannot carry the mean torque")
        bl_exact = int(cm.bl_exact[j])

        def torque_bl(d: float) -> float:
            return clearance_law(d, 0.0, p_bl[BL_K], p_bl[BL_C], xb, p_bl[BL_SIGMA], p_bl[BL_DAMP_ALWAYS], bl_exact,
                                backlash_region(d, xb))[0]  # 003 eq. 6 / 004 eq. 14 # fmt: skip

        return _invert(torque_bl, transmitted, max(xb, 1e-6) * 2)
    if isinstance(c, Shaft):
        k = c.stiffness_nm_rad
        if k == 0.0:
            if transmitted != 0.0:
                raise ModelError(cm.model.source_path, f"couplings[{jc}]", "zero-stiffness shaft cannot carry the mean torque")
            return 0.0
        return transmitted / k
    if isinstance(c, ClutchDamper):
        j = int(cm.coupling_local[jc])
        cd_exact = int(cm.clutch_exact[j])
        p_cd = [float(x) for x in cm.clutch_par[j]]
        phi = float(p_cd[CD_PHI])

        def torque(d: float) -> float:
            return clutch_damper_law(d, 0.0, p_cd[CD_K1], p_cd[CD_K2], phi, p_cd[CD_H1], p_cd[CD_H2], p_cd[CD_SIGMA],
                                     p_cd[CD_SIGMA_V], cd_exact, clutch_stage_region(d, phi), 0)[0]  # 004 eq. 10-12 # fmt: skip

        return _invert(torque, transmitted, max(phi, 1e-3))
    assert isinstance(c, GearMesh)
    j = int(cm.coupling_local[jc])
    me_exact = int(cm.mesh_exact[j])
    p_me = [float(x) for x in cm.mesh_par[j]]
    km, xb = float(p_me[MESH_K]), float(p_me[MESH_XB])
    if transmitted == 0.0:
        return 0.0
    if km == 0.0:
        raise ModelError(cm.model.source_path, f"couplings[{jc}]", "zero-stiffness mesh cannot carry the mean torque")

    def force(d: float) -> float:
        return clearance_law(d, 0.0, km, p_me[MESH_C], xb, p_me[MESH_SIGMA], p_me[MESH_DAMP_ALWAYS], me_exact,
                        backlash_region(d, xb))[0]  # 004 eq. 13 / 14, mean stiffness # fmt: skip

    return _invert(force, transmitted, max(xb, 1e-6) * 2)


def initial_state(
    cm: CompiledModel,
    engine_body: str,
    speed_rad_s: float,
    mean_torque_nm: float,
    static_equilibrium: bool = True,
    pinned_rad_s: dict[str, float] | None = None,
) -> InitialState:
    """Initial angles and speeds at the mean operating condition (module docstring).

    Args:
        cm: compiled model (its contact forms are used for the inversion).
        engine_body: body carrying the engine torque; its angle starts at 0.
        speed_rad_s: engine-body speed (rad/s).
        mean_torque_nm: mean engine torque T_m (N m).
        static_equilibrium: if False, all deflections are zero (rigid speeds only).
        pinned_rad_s: speeds of bodies the constraints leave free (shifting drivelines only).
    """
    n = cm.n_bodies
    e = cm.body_index(engine_body)
    shifting = [
        c.name
        for c in cm.model.couplings
        if isinstance(c, (FrictionClutch, Synchronizer, PlanetarySet, *NL_TYPES))
    ]
    if shifting or pinned_rad_s:
        if static_equilibrium:
            raise ModelError(
                cm.model.source_path,
                "initial.static_equilibrium",
                f"static equilibrium is solved for fixed-ratio drivelines only; {', '.join(shifting[:3]) or 'pinned speeds'}"
                f"{' ...' if len(shifting) > 3 else ''} need initial.static_equilibrium: false",
            )
        speed = constrained_speeds(cm.model, engine_body, speed_rad_s, pinned_rad_s)
        return InitialState(np.zeros(n), speed, 0.0)
    groups = cm.rigid_group
    if np.any(groups != groups[e]):
        lone = [cm.body_names[i] for i in range(n) if groups[i] != groups[e]]
        raise ModelError(
            cm.model.source_path,
            "couplings",
            f"bodies {', '.join(lone)} are not tied to the engine body {engine_body!r} by shafts, clutch dampers or meshes",
        )
    ratio = cm.rigid_ratio / cm.rigid_ratio[e]
    speed = speed_rad_s * ratio
    if not static_equilibrium:
        return InitialState(np.zeros(n), speed, 0.0)

    inertia = cm.inertia_kg_m2
    ext = mean_torques(cm, engine_body, mean_torque_nm, speed)
    alpha = float(ratio @ ext / (inertia @ ratio**2))  # rigid-mode acceleration, virtual work
    load = ext - inertia * ratio * alpha  # torque each body must pass on, accelerating frame

    # spanning tree of deflection couplings from the engine body
    names = cm.body_names
    idx = {nm: i for i, nm in enumerate(names)}
    adj: list[list[tuple[int, object]]] = [[] for _ in range(n)]
    edges = [c for c in cm.model.couplings if isinstance(c, (Shaft, ClutchDamper, TorsionalBacklash, GearMesh))]
    for c in edges:
        a, b = idx[c.body_a], idx[c.body_b]
        adj[a].append((b, c))
        adj[b].append((a, c))
    parent: list[tuple[int, object] | None] = [None] * n
    seen = [False] * n
    seen[e] = True
    order = []
    queue = deque([e])
    used = 0
    while queue:
        i = queue.popleft()
        order.append(i)
        for j, c in adj[i]:
            if not seen[j]:
                seen[j] = True
                parent[j] = (i, c)
                used += 1
                queue.append(j)
    if used != len(edges):
        raise ModelError(
            cm.model.source_path,
            "couplings",
            "closed loop of shafts / clutch dampers / meshes: static equilibrium is solved on a tree only "
            "(set initial.static_equilibrium: false)",
        )

    # leaves first: net torque on each body from its children + its own load -> parent coupling
    net = load.copy()
    defl: dict[int, float] = {}
    for i in reversed(order[1:]):
        p, c = parent[i]  # type: ignore[misc]
        need = -net[i]  # torque the parent coupling must apply to body i
        if isinstance(c, GearMesh):
            if idx[c.body_b] == i:
                force = need / c.base_radius_b_m  # tau_b = r_b F
                on_parent = -c.base_radius_a_m * force  # tau_a = -r_a F
            else:
                force = -need / c.base_radius_a_m
                on_parent = c.base_radius_b_m * force
            defl[i] = _deflection(c, cm, force)
        else:
            t = need if idx[c.body_b] == i else -need  # tau_b = T, tau_a = -T
            on_parent = -t if idx[c.body_b] == i else t
            defl[i] = _deflection(c, cm, t)
        net[p] += on_parent
    residual = net[e]
    if abs(residual) > 1e-6 * max(1.0, float(np.abs(ext).max())):  # pragma: no cover - virtual work guarantees 0
        raise ModelError(cm.model.source_path, "initial", f"static balance residual {residual:g} N m at the engine body")

    angle = np.zeros(n)
    for i in order[1:]:
        p, c = parent[i]  # type: ignore[misc]
        d = defl[i]
        if isinstance(c, GearMesh):  # delta = r_a*theta_a - r_b*theta_b
            if idx[c.body_b] == i:
                angle[i] = (c.base_radius_a_m * angle[p] - d) / c.base_radius_b_m
            else:
                angle[i] = (d + c.base_radius_b_m * angle[p]) / c.base_radius_a_m
        elif idx[c.body_b] == i:  # d = theta_a - theta_b
            angle[i] = angle[p] - d
        else:
            angle[i] = angle[p] + d
    return InitialState(angle, speed, alpha)
