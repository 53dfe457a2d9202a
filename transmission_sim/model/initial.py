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
A mesh carrying zero force sits at the centre of its backlash (delta = 0); a mesh on a compliant
support (mesh_support.py) deflects by its own law plus ``F / k_s`` between its gears, and the
support body starts at ``x = F / k_s`` (at rest). Closed loops of
deflection couplings are not supported (ModelError; use ``static_equilibrium: false``).
"""

from __future__ import annotations

from collections import deque

import numpy as np

from .compile import CompiledModel
from .errors import ModelError
from .kinematics import constrained_speeds
from .signals import InitialState

__all__ = ["initial_state", "mean_torques"]


def mean_torques(cm: CompiledModel, engine_body: str, mean_torque_nm: float, speed_rad_s: np.ndarray) -> np.ndarray:
    """External mean torque on every body (N m) at the given speeds: the engine's plus each
    coupling's ``mean_torques()`` (drags, loads)."""
    idx = {n: i for i, n in enumerate(cm.body_names)}
    speed = dict(zip(cm.body_names, speed_rad_s))
    t = np.zeros(cm.n_bodies)
    t[idx[engine_body]] += mean_torque_nm
    for c in cm.model.couplings:
        for body, torque in c.mean_torques(speed):
            t[idx[body]] += torque
    return t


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
    shifting = [c.name for c in cm.model.couplings if not c.FIXED_RATIO]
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
    moving = np.array([not b.translational for b in cm.model.bodies])  # mesh supports start at rest
    if np.any((groups != groups[e]) & moving):
        lone = [cm.body_names[i] for i in range(n) if groups[i] != groups[e] and moving[i]]
        raise ModelError(
            cm.model.source_path,
            "couplings",
            f"bodies {', '.join(lone)} are not tied to the engine body {engine_body!r} by shafts, clutch dampers or meshes",
        )
    ratio = np.where(moving, cm.rigid_ratio / cm.rigid_ratio[e], 0.0)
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
    edges = [(jc, c, c.static_edge()) for jc, c in enumerate(cm.model.couplings) if c.static_edge() is not None]
    for edge in edges:
        a, b = idx[edge[2][0]], idx[edge[2][2]]
        adj[a].append((b, edge))
        adj[b].append((a, edge))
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
    carried: dict[str, float] = {}  # coupling name -> generalized force it carries (N for a mesh)
    for i in reversed(order[1:]):
        p, (jc, c, (body_a, ca, body_b, cb)) = parent[i]  # type: ignore[misc]
        need = -net[i]  # torque the parent coupling must apply to body i; tau_a = -c_a F, tau_b = -c_b F
        if idx[body_b] == i:
            force = need / -cb
            on_parent = -ca * force
        else:
            force = -need / ca
            on_parent = -cb * force
        defl[i] = c.static_deflection(cm, int(cm.coupling_local[jc]), force, f"couplings[{jc}]")  # type: ignore[attr-defined]
        carried[c.name] = force  # type: ignore[attr-defined]
        net[p] += on_parent
    residual = net[e]
    if abs(residual) > 1e-6 * max(1.0, float(np.abs(ext).max())):  # pragma: no cover - virtual work guarantees 0
        raise ModelError(cm.model.source_path, "initial", f"static balance residual {residual:g} N m at the engine body")

    angle = np.zeros(n)
    for i in order[1:]:
        p, (_, _, (body_a, ca, body_b, cb)) = parent[i]  # type: ignore[misc]
        if idx[body_b] == i:  # q = c_a theta_a + c_b theta_b
            angle[i] = (defl[i] - ca * angle[p]) / cb
        else:
            angle[i] = (defl[i] - cb * angle[p]) / ca
    for c in cm.model.couplings:  # a mesh support carries its mesh's force: x = F / k_s (mesh_support.py)
        support_of = getattr(c, "support_position_m", None)
        if support_of is not None:
            angle[idx[c.body]] = support_of(carried.get(c.mesh, 0.0))  # type: ignore[attr-defined]
    return InitialState(angle, speed, alpha)
