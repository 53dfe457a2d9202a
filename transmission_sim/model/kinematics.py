"""Rigid-body kinematics: the speed ratio of every body in the rigid (zero-deflection) motion.

Shafts, clutch dampers and torsional backlash tie speeds 1:1; a gear mesh ties
``omega_b = omega_a * r_a / r_b`` (zero relative velocity along the line of action,
``r_a*omega_a = r_b*omega_b``). Drags, relative drags and loads do not constrain the motion. The
ratios are found by graph traversal from a reference body (ratio 1); each connected group of
bodies is one rigid-body mode (:func:`rigid_ratios`).

Shifting drivelines (planetary sets, clutches, synchronizers) have no fixed ratios: which
elements tie which speeds depends on what is closed. :func:`constrained_speeds` solves the speed
constraints of the elements closed at the start (``C omega = 0``, planetary meshes as three-body
rows, closed brakes as ``omega = 0``) with the engine speed given, by least squares; bodies the
constraints leave free take the minimum-norm solution (zero speed for a free group) unless pinned.
"""

from __future__ import annotations

from collections import deque

import numpy as np

from .elements import GROUND
from .errors import ModelError
from .schema import ModelDescription

__all__ = ["constrained_speeds", "rigid_ratios"]


def rigid_ratios(model: ModelDescription, reference: str | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Rigid speed ratio per body and the index of its connected group.

    Args:
        model: the driveline.
        reference: body whose ratio is 1 (default: the first body). Other groups are referred to
            their first body.

    Returns:
        ``(ratios, group)``: float64 (n_bodies,) and int64 (n_bodies,), group 0 holds ``reference``.

    Raises:
        ModelError: if a closed loop of meshes has inconsistent ratios.
    """
    names = model.body_names
    n = len(names)
    adj: list[list[tuple[int, float, int]]] = [[] for _ in range(n)]
    for ci, c in enumerate(model.couplings):
        edge = c.ratio_edge()
        if edge is None:
            continue
        a, b, r = names.index(edge[0]), names.index(edge[1]), edge[2]
        adj[a].append((b, r, ci))  # ratio_b = ratio_a * r
        adj[b].append((a, 1.0 / r, ci))
    ratios = np.full(n, np.nan)
    group = np.full(n, -1, dtype=np.int64)
    order = list(range(n))
    if reference is not None:
        ref = names.index(reference)
        order.remove(ref)
        order.insert(0, ref)
    g = 0
    for start in order:
        if group[start] >= 0:
            continue
        ratios[start], group[start] = 1.0, g
        queue = deque([start])
        while queue:
            i = queue.popleft()
            for j, r, ci in adj[i]:
                want = ratios[i] * r
                if group[j] < 0:
                    ratios[j], group[j] = want, g
                    queue.append(j)
                elif abs(ratios[j] / want - 1.0) > 1e-9:
                    raise ModelError(
                        model.source_path,
                        f"couplings[{ci}]",
                        f"closed loop with inconsistent rigid speed ratio at body {names[j]!r} "
                        f"({ratios[j]:.6g} vs {want:.6g})",
                    )
        g += 1
    return ratios, group


def constrained_speeds(
    model: ModelDescription, engine_body: str, speed_rad_s: float, pinned: dict[str, float] | None = None
) -> np.ndarray:
    """Body speeds (rad/s) that satisfy the constraints closed at the start (module docstring).

    Closed at the start: shafts, clutch dampers, torsional backlash, gear meshes, planetary
    meshes, nl elements with ``RIGID = True`` (e.g. a dual-mass flywheel), friction clutches with
    ``initial_capacity_nm > 0`` and synchronizers whose ``initial_position_m`` reaches the dogs.

    Args:
        pinned: extra body speeds (rad/s) by name, e.g. for a free primary shaft.

    Raises:
        ModelError: if the closed elements contradict each other or the pinned speeds (tie-up).
    """
    names = model.body_names
    n = len(names)
    idx = {nm: i for i, nm in enumerate(names)}
    rows: list[np.ndarray] = []

    def tie(pairs: list[tuple[str, float]]) -> None:
        g = np.zeros(n)
        for body, coef in pairs:
            if body != GROUND:
                g[idx[body]] += coef
        if np.any(g):
            rows.append(g)

    for c in model.couplings:
        for t in c.speed_ties():
            tie(list(t))
    given = {engine_body: speed_rad_s, **(pinned or {})}
    rhs = [0.0] * len(rows)
    scale = max(1.0, max((float(np.abs(r).max()) for r in rows), default=1.0))
    for body, w in given.items():
        g = np.zeros(n)
        g[idx[body]] = scale
        rows.append(g)
        rhs.append(w * scale)
    a = np.array(rows)
    b = np.array(rhs)
    omega, *_ = np.linalg.lstsq(a, b, rcond=None)
    resid = a @ omega - b
    tol = 1e-9 * scale * max(1.0, max(abs(w) for w in given.values()))
    if np.any(np.abs(resid) > tol):
        worst = int(np.argmax(np.abs(resid)))
        raise ModelError(
            model.source_path,
            "initial",
            f"the elements closed at the start contradict each other or the given speeds (tie-up; "
            f"residual {resid[worst]:.3g} in constraint {worst}): check initial capacities and sleeve positions",
        )
    return omega
