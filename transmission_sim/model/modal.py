"""Linear modal analysis: natural frequencies and mode shapes of the undamped, linearised model.

Mass matrix ``M = diag(I)``; stiffness ``K = sum_e k_e g_e g_e^T`` over the linear terms of every
coupling (:func:`linear_terms`), each element linearised by its own module at the modal operating
point: every backlash closed (in contact), clutch dampers and dual-mass flywheels in their first
stage, synchronizers with the dogs engaged at the start as their dog stiffness (shaft ``k``,
clutch damper ``k_c1`` 004 eq. 1-2, mesh mean ``k_m`` on ``[r_a, -r_b]`` 004 eq. 3-7, planetary
meshes on their three-body rows). An ``nl`` element (speed/angle law, ``elements/nl_dispatch.py``)
is linearised numerically: central differences of its compiled law in the twist (stiffness) and in
the speed of body_a (damping, for the stability estimate), at the twist its class names
(``linear_twist_rad()``, default 0) and at rest. Friction clutches that start
with a capacity are locked: constraints ``theta_a = theta_b`` (or ``= 0`` to ground), eliminated
on the null space ``T`` of the constraint rows; slipping ones, open synchronizers, drags and
loads add no stiffness.

``T^T K T q = omega^2 T^T M T q`` is solved with ``scipy.linalg.eigh``. The rigid-body (zero)
modes, one per free subsystem under that lock state (the null space of ``T^T K T``, its size from
the rank), are dropped from the frequencies and reported in ``rigid_shapes``.

Mode shapes are referred to the rigid ratios, ``theta_i / ratio_i`` (the rigid mode is all ones, as
in 004 Table 3), then scaled so the entry of largest magnitude is +1.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from .elements.base import LinearTerm
from .kinematics import rigid_ratios
from .schema import ModelDescription

__all__ = ["Modes", "linear_terms", "modal_analysis", "rigid_ties", "stiffness_matrix"]


@dataclass(frozen=True, eq=False)
class Modes:
    """Result of :func:`modal_analysis`.

    Attributes:
        body_names: bodies, model order.
        frequencies_hz: non-zero natural frequencies (n_modes,), ascending (Hz).
        shapes: (n_bodies, n_modes), referred to the rigid ratios, max-abs normalised to +1.
        rigid_mode_count: number of rigid-body (zero-frequency) modes dropped.
        rigid_shapes: (n_bodies, rigid_mode_count), referred to the rigid ratios (ones on a group).
    """

    body_names: tuple[str, ...]
    frequencies_hz: np.ndarray
    shapes: np.ndarray
    rigid_mode_count: int
    rigid_shapes: np.ndarray


def linear_terms(model: ModelDescription) -> list[tuple[str, LinearTerm]]:
    """(coupling name, term) of every coupling's linearisation at the modal operating point."""
    out: list[tuple[str, LinearTerm]] = []
    for c in model.couplings:
        out += [(c.name, t) for t in c.linear_terms()]
    return out


def rigid_ties(model: ModelDescription) -> np.ndarray:
    """Constraint rows (n_ties, n_bodies) of the elements locked at the start (friction clutches)."""
    names = model.body_names
    rows = []
    for c in model.couplings:
        for tie in c.rigid_ties():
            g = np.zeros(len(names))
            for body, coef in tie:
                g[names.index(body)] += coef
            rows.append(g)
    return np.array(rows).reshape(len(rows), len(names))


def stiffness_matrix(model: ModelDescription) -> np.ndarray:
    """Tangent stiffness at the modal operating point (N m/rad), all bodies (ties not applied)."""
    names = model.body_names
    k = np.zeros((len(names), len(names)))
    for _, t in linear_terms(model):
        g = np.zeros(len(names))
        for body, coef in t.coefficients:
            g[names.index(body)] += coef
        k += t.stiffness * np.outer(g, g)  # 004 eq. 7
    return k


def _normalise(shape: np.ndarray) -> np.ndarray:
    i = int(np.argmax(np.abs(shape)))
    return shape / shape[i]


def modal_analysis(model: ModelDescription, reference_body: str | None = None) -> Modes:
    """Undamped natural frequencies and mode shapes (module docstring).

    Args:
        model: the driveline.
        reference_body: body with rigid ratio 1 (default: the first body, e.g. the flywheel).
    """
    m = np.array([b.inertia_kg_m2 for b in model.bodies])
    k = stiffness_matrix(model)
    ratio, _ = rigid_ratios(model, reference_body)
    ties = rigid_ties(model)
    t = scipy.linalg.null_space(ties) if ties.shape[0] else np.eye(len(m))  # locked clutches eliminated
    kr = t.T @ k @ t
    mr = t.T @ np.diag(m) @ t
    n_free = kr.shape[0]
    scale = float(np.abs(kr).max()) if kr.size else 0.0
    n_rigid = n_free - (np.linalg.matrix_rank(kr, tol=1e-9 * scale) if scale > 0.0 else 0)
    w2, q = scipy.linalg.eigh(kr, mr)
    order = np.argsort(w2)
    w2, q = w2[order], q[:, order]
    referred = (t @ q) / ratio[:, None]
    rigid = referred[:, :n_rigid]
    rigid = np.column_stack([_normalise(rigid[:, j]) for j in range(n_rigid)]) if n_rigid else rigid
    flex = referred[:, n_rigid:]
    shapes = np.column_stack([_normalise(flex[:, j]) for j in range(flex.shape[1])]) if flex.shape[1] else flex
    freqs = np.sqrt(np.clip(w2[n_rigid:], 0.0, None)) / (2 * np.pi)
    return Modes(
        body_names=model.body_names,
        frequencies_hz=freqs,
        shapes=shapes,
        rigid_mode_count=n_rigid,
        rigid_shapes=rigid,
    )
