"""Rigid-body kinematics: the speed ratio of every body in the rigid (zero-deflection) motion.

Shafts and clutch dampers tie speeds 1:1; a gear mesh ties ``omega_b = omega_a * r_a / r_b``
(zero relative velocity along the line of action, ``r_a*omega_a = r_b*omega_b``). Drags, relative
drags and loads do not constrain the motion. The ratios are found by graph traversal from a
reference body (ratio 1); each connected group of bodies is one rigid-body mode.
"""

from __future__ import annotations

from collections import deque

import numpy as np

from .elements import ClutchDamper, GearMesh, Shaft
from .errors import ModelError
from .schema import ModelDescription

__all__ = ["rigid_ratios"]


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
        if isinstance(c, (Shaft, ClutchDamper)):
            a, b, r = names.index(c.body_a), names.index(c.body_b), 1.0
        elif isinstance(c, GearMesh):
            a, b, r = names.index(c.body_a), names.index(c.body_b), c.base_radius_a_m / c.base_radius_b_m
        else:
            continue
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
