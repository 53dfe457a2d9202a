"""Bearing reactions from gear-mesh forces by rigid-shaft statics (seed 000 eq. 1-3).

Pure numpy, no ROS. Inputs per sample: the mesh forces of the torsional model, either as 000 eq. 1
components (tangential ``F_t``, radial ``F_r``, axial ``F_a`` per mesh, ``GearMesh.force_components``)
or as the line-of-action force ``F`` per mesh (``mesh_force_n`` of /driveline/state); the geometry
is :class:`~transmission_sim.model.geometry.Geometry`. Output: the force each bearing exerts on
the housing, ``[sample][bearing][x, y, z]`` (N, housing frame), as in BearingForces.msg.

Local frame of a gear (000 Figure 4, "local reference systems"): ``u`` = unit vector from its shaft
centre to the mating shaft centre (radial), ``t = z x u`` (tangential), ``z`` (axial). With the
shaft's rotation sense ``s`` (+1 ``ccw``, -1 ``cw``, :class:`ShaftGeometry.spin`), the force on the
gear of side ``b`` (driven, torque ``+r_b F``) and on the gear of side ``a`` (driver) is::

    f_b = + s_b F_t t_b - |F_r| u_b + F_a z                               (000 eq. 1 in the local frame)
    f_a = - s_a F_t t_a - |F_r| u_a - F_a z        (= -f_b, since u_a = -u_b and s_a = -s_b)

The radial component always pushes the gears apart, on either flank, so it enters as ``|F_r|``
(``force_components`` returns it with the sign of F). ``F_a = F_t tan(beta)``: the sign of the
mesh's ``helix_angle_rad`` sets the thrust direction (beta > 0: the driven gear is pushed to +z
under drive-flank load). ``F`` from the line of action gives ``F_t = F cos(alpha_t)``,
``|F_r| = |F| sin(alpha_t)``, ``F_a = F_t tan(beta)``: the force vector lies on the transverse line
of action, turned by ``alpha_t`` from the tangent towards the separating direction.

Shaft statics (000 eq. 2; bending and bearing/housing compliance neglected). Shaft with bearings
``lo`` at ``z_lo`` and ``hi`` at ``z_hi`` (``L = z_hi - z_lo``), gear at ``z_g``, contact point at
``r_p u`` from the axis, transverse force ``P = (f_x, f_y)``, axial force ``f_z``. Force and moment
balance about ``lo`` (the axial force acts at the pitch radius: moment arm ``r_p``) give the forces
on the housing::

    H_hi = ((z_g - z_lo) P - r_p f_z u) / L,    H_lo = P - H_hi                (000 eq. 2, per gear)

summed over all gears of the shaft (superposition, after the local-to-global step above). The
torque ``r_p F_t`` about the shaft axis goes into the shaft, not the bearings. The coaxial primary
shafts are one shaft (000): one :class:`ShaftGeometry` lists both bodies.

Axial loads (the total axial force on the shaft ``K = sum f_z``):

- two ``radial`` bearings: the ``locating`` one takes ``K``.
- a ``tapered_x`` pair (X arrangement: each bearing locates the shaft in one direction, the
  high-z one against +z), SKF rule for adjusted single-row tapered roller bearings, with the
  induced axial forces ``S = 0.5 F_r / Y`` from each bearing's radial load ``F_r = |H_xy|``::

      A_hi = max(S_hi, S_lo + K),   A_lo = A_hi - K       (both >= 0; SKF load cases 1a-1c, 2a-2c)
      H_z(hi) = +A_hi,   H_z(lo) = -A_lo                  (the cups are pushed outwards; sum = K)

  This is the one nonlinear step after the matrix product: a max per pair.
- differential bevel gears (000 eq. 3): ``A_hs = 2 |Torque_hs| tan(alpha_c) cos(gamma) / r_p_hs``
  per half shaft. The side gears push the case halves apart; in the X pair this reaches the housing
  through the cone of the same side: ``H_z(hi) += A_hs(high-z side)``, ``H_z(lo) -= A_hs(low-z side)``
  (self-equilibrated when both half-shaft torques are equal). The factor 2 is 000's as printed.

Cost: :func:`build_bearing_map` precomputes the matrices once; each call is one matrix product
(``[n, 3 n_mesh] @ [3 n_mesh, 3 n_bearing]``; line of action: ``[F, |F|] @ [2 n_mesh, 3 n_bearing]``,
done as two half products), plus the per-pair max of the tapered bearings and the bevel term.

Units: forces (N), torques (N m), lengths (m), angles (rad).
"""

from __future__ import annotations

import functools
import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt
from numba import njit

from .errors import ModelError
from .geometry import Geometry, check_meshes, pitch_radii_m

__all__ = [
    "BearingMap",
    "bearing_forces",
    "bearing_forces_from_mesh_forces",
    "build_bearing_map",
    "mesh_force_components",
    "model_meshes",
]

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class BearingMap:
    """Precomputed linear maps from mesh forces to bearing forces on the housing.

    Attributes:
        bearing_names: Output bearings (geometry order).
        mesh_names: Input meshes (column order of the input arrays).
        component_matrix: ``(3 n_mesh, 3 n_bearing)``: ``[F_t, |F_r|, F_a]`` per mesh -> ``[x, y, z]``
            per bearing (tapered pairs: the shaft's axial load ``K`` on the high-z bearing, split later).
        force_matrix: ``(2 n_mesh, 3 n_bearing)``: ``[F_1..F_m, |F_1|..|F_m|]`` (line of action) -> same.
        tapered_hi, tapered_lo: Bearing indices of the tapered_x pairs (high-z, low-z bearing).
        tapered_gather: Flat columns (hi x, hi y, lo x, lo y, hi z) of all pairs, for one gather.
        half_s_over_y_hi, half_s_over_y_lo: ``0.5 / Y`` of those bearings (-).
        half_shafts: Couplings whose torques feed the bevel thrusts (000 eq. 3), input order.
        bevel_matrix: ``(n_half_shafts, 3 n_bearing)``: ``|Torque_hs|`` -> axial bearing forces.
    """

    bearing_names: tuple[str, ...]
    mesh_names: tuple[str, ...]
    component_matrix: FloatArray
    force_matrix: FloatArray
    tapered_hi: npt.NDArray[np.intp]
    tapered_lo: npt.NDArray[np.intp]
    half_s_over_y_hi: FloatArray
    half_s_over_y_lo: FloatArray
    half_shafts: tuple[str, ...]
    bevel_matrix: FloatArray
    tapered_gather: npt.NDArray[np.intp]

    @property
    def n_bearings(self) -> int:
        return len(self.bearing_names)


def model_meshes(model: Any) -> dict[str, Any]:
    """``{name: GearMesh}`` of a ``ModelDescription`` (model order)."""
    from .elements import GearMesh

    return {c.name: c for c in model.couplings if isinstance(c, GearMesh)}


def build_bearing_map(
    geometry: Geometry,
    meshes: Mapping[str, Any] | Iterable[Any],
    mesh_order: Sequence[str] | None = None,
) -> BearingMap:
    """Precompute the statics of every shaft of ``geometry`` for the ``GearMesh`` objects ``meshes``.

    Args:
        geometry: Validated geometry (:func:`~transmission_sim.model.geometry.load_geometry`).
        meshes: The model's gear meshes, ``{name: GearMesh}`` or an iterable of them.
        mesh_order: Column order of the input arrays (default: the order of ``meshes``); e.g. the
            compiled model's ``mesh_names`` as in /driveline/state.

    Raises:
        ModelError: a mesh is not placed, a body is on the wrong shaft, a centre distance does not
            match the pitch radii (geometry file and key).
    """
    by_name = dict(meshes) if isinstance(meshes, Mapping) else {m.name: m for m in meshes}
    order = tuple(mesh_order) if mesh_order is not None else tuple(by_name)
    for name in order:
        if name not in by_name:
            raise ModelError(geometry.file, f"{geometry.path}.gears", f"mesh {name!r} of the input order is unknown")
    check_meshes(geometry, order, by_name)  # sides on their shafts, centre distances

    nb, nm = len(geometry.bearings), len(order)
    comp = np.zeros((3 * nm, 3 * nb))
    force = np.zeros((2 * nm, 3 * nb))
    locating_or_hi = {}
    for s in geometry.shafts:
        lo, hi = geometry.bearings_of(s.name)
        b = geometry.bearings[lo]
        if b.type == "radial":
            locating_or_hi[s.name] = lo if b.locating else hi
        else:
            locating_or_hi[s.name] = hi  # tapered_x pair: K parked on the high-z bearing, split later

    for j, name in enumerate(order):
        mesh = by_name[name]
        ra, rb, alpha_t = pitch_radii_m(mesh)
        for side, r_p, sign in (("a", ra, -1.0), ("b", rb, 1.0)):
            g = geometry.gear(name, side)
            own = geometry.shaft(g.shaft)
            mate = geometry.shaft(geometry.gear(name, "b" if side == "a" else "a").shaft)
            dx, dy = mate.x_m - own.x_m, mate.y_m - own.y_m
            a = math.hypot(dx, dy)
            u = np.array([dx / a, dy / a])        # local radial: towards the mating shaft
            t = np.array([-u[1], u[0]])           # local tangential: z x u
            # unit forces on this gear per input component, global frame (local -> global)
            per_component = (
                (sign * own.spin * t, 0.0),       # F_t: drives side b forward, brakes side a  (000 eq. 1)
                (-u, 0.0),                        # |F_r|: pushes away from the mate          (000 eq. 1)
                (np.zeros(2), sign),              # F_a: +z on side b, -z on side a           (000 eq. 1)
            )
            lo, hi = geometry.bearings_of(own.name)
            z_lo, z_hi = geometry.bearings[lo].z_m, geometry.bearings[hi].z_m
            span = z_hi - z_lo
            ax = locating_or_hi[own.name]
            for c, (p, fz) in enumerate(per_component):
                h_hi = ((g.z_m - z_lo) * p - r_p * fz * u) / span  # 000 eq. 2, moment balance about lo
                h_lo = p - h_hi                                     # 000 eq. 2, force balance
                row = comp[3 * j + c]
                row[3 * hi:3 * hi + 2] += h_hi
                row[3 * lo:3 * lo + 2] += h_lo
                row[3 * ax + 2] += fz                               # axial: locating (or tapered pair)
            # line of action F -> (F_t, |F_r|, F_a) = (F cos a_t, |F| sin a_t, F cos a_t tan b)  (000 eq. 1)
        ct, st, tb = math.cos(alpha_t), math.sin(alpha_t), math.tan(mesh.helix_angle_rad)
        force[j] = ct * comp[3 * j] + ct * tb * comp[3 * j + 2]
        force[nm + j] = st * comp[3 * j + 1]

    hi_idx, lo_idx, y_hi, y_lo = [], [], [], []
    for s in geometry.shafts:
        lo, hi = geometry.bearings_of(s.name)
        if geometry.bearings[lo].type == "tapered_x":
            hi_idx.append(hi)
            lo_idx.append(lo)
            y_hi.append(0.5 / float(geometry.bearings[hi].y_factor))  # type: ignore[arg-type]
            y_lo.append(0.5 / float(geometry.bearings[lo].y_factor))  # type: ignore[arg-type]

    half_shafts: list[str] = []
    bevel_rows: list[FloatArray] = []
    for s in geometry.shafts:
        if s.bevel is None:
            continue
        lo, hi = geometry.bearings_of(s.name)
        k = s.bevel.thrust_per_torque_1_m  # 000 eq. 3
        for coupling, idx, direction in ((s.bevel.half_shaft_low_z, lo, -1.0), (s.bevel.half_shaft_high_z, hi, 1.0)):
            row = np.zeros(3 * nb)
            row[3 * idx + 2] = direction * k  # outward on the housing at the bearing of that side
            half_shafts.append(coupling)
            bevel_rows.append(row)

    hi_a, lo_a = np.array(hi_idx, dtype=np.intp), np.array(lo_idx, dtype=np.intp)
    return BearingMap(
        bearing_names=geometry.bearing_names,
        mesh_names=order,
        component_matrix=comp,
        force_matrix=force,
        tapered_hi=hi_a,
        tapered_lo=lo_a,
        half_s_over_y_hi=np.array(y_hi, dtype=np.float64),
        half_s_over_y_lo=np.array(y_lo, dtype=np.float64),
        half_shafts=tuple(half_shafts),
        bevel_matrix=np.array(bevel_rows, dtype=np.float64).reshape(len(bevel_rows), 3 * nb),
        tapered_gather=np.concatenate([3 * hi_a, 3 * hi_a + 1, 3 * lo_a, 3 * lo_a + 1, 3 * hi_a + 2]),
    )


def mesh_force_components(force_n: npt.ArrayLike, meshes: Sequence[Any]) -> FloatArray:
    """``[sample][mesh][F_t, |F_r|, F_a]`` (N) from line-of-action forces ``[sample][mesh]`` (000 eq. 1).

    Uses ``GearMesh.force_components`` of each mesh (in the column order of ``force_n``); the radial
    part is made a magnitude (it separates the gears on either flank).
    """
    f = np.asarray(force_n, dtype=np.float64)
    f2 = f.reshape(-1, f.shape[-1])
    if f2.shape[1] != len(meshes):
        raise ValueError(f"force_n has {f2.shape[1]} meshes per sample, expected {len(meshes)}")
    out = np.empty(f2.shape + (3,))
    for j, m in enumerate(meshes):
        ft, fr, fa = m.force_components(f2[:, j])  # 000 eq. 1
        out[:, j, 0], out[:, j, 1], out[:, j, 2] = ft, np.abs(fr), fa
    return out.reshape(f.shape + (3,))


def bearing_forces(
    bmap: BearingMap,
    components_n: npt.ArrayLike,
    half_shaft_torque_nm: npt.ArrayLike | None = None,
) -> FloatArray:
    """Forces on the housing ``[sample][bearing][xyz]`` (N) from ``[sample][mesh][F_t, F_r, F_a]`` (N).

    ``F_r`` is taken as a magnitude. ``half_shaft_torque_nm``: ``[sample][half shaft]`` or
    ``[half shaft]`` (held for all samples), order ``bmap.half_shafts``; required when the geometry
    has a bevel differential. A single sample ``[mesh][3]`` gives ``[bearing][3]``.
    """
    c = np.asarray(components_n, dtype=np.float64)
    single = c.ndim == 2
    c = c.reshape(-1, len(bmap.mesh_names), 3).copy() if not single else c.reshape(1, -1, 3).copy()
    if c.shape[1] != len(bmap.mesh_names):
        raise ValueError(f"components have {c.shape[1]} meshes, expected {len(bmap.mesh_names)}")
    np.abs(c[:, :, 1], out=c[:, :, 1])
    out = _finish(bmap, c.reshape(c.shape[0], -1) @ bmap.component_matrix, half_shaft_torque_nm)  # 000 eq. 2
    return out[0] if single else out


def bearing_forces_from_mesh_forces(
    bmap: BearingMap,
    mesh_force_n: npt.ArrayLike,
    half_shaft_torque_nm: npt.ArrayLike | None = None,
) -> FloatArray:
    """Forces on the housing ``[sample][bearing][xyz]`` (N) from line-of-action forces ``[sample][mesh]``
    (``mesh_force_n`` of /driveline/state, columns in ``bmap.mesh_names`` order)."""
    f = np.asarray(mesh_force_n, dtype=np.float64)
    single = f.ndim == 1
    f = f.reshape(-1, len(bmap.mesh_names))
    nm = len(bmap.mesh_names)
    lin = f @ bmap.force_matrix[:nm] + np.abs(f) @ bmap.force_matrix[nm:]  # 000 eq. 1 + eq. 2
    out = _finish(bmap, lin, half_shaft_torque_nm)
    return out[0] if single else out


def _finish(bmap: BearingMap, flat: FloatArray, half_shaft_torque_nm: npt.ArrayLike | None) -> FloatArray:
    """Tapered-pair axial split and bevel thrusts on the ``[sample][3 n_bearing]`` product, in place."""
    n = flat.shape[0]
    if bmap.tapered_hi.size:
        _tapered_split(flat, bmap.tapered_gather, bmap.tapered_hi, bmap.tapered_lo, bmap.half_s_over_y_hi,
                       bmap.half_s_over_y_lo)
    if bmap.half_shafts:
        if half_shaft_torque_nm is None:
            raise ValueError(f"the geometry has a bevel differential: half_shaft_torque_nm is required "
                             f"({', '.join(bmap.half_shafts)})")
        tq = np.abs(np.asarray(half_shaft_torque_nm, dtype=np.float64))
        flat += (tq if tq.ndim == 1 else tq.reshape(n, -1)) @ bmap.bevel_matrix  # 000 eq. 3
    return flat.reshape(n, bmap.n_bearings, 3)


@njit(cache=True, nogil=True)
def _tapered_split(flat, gather, hi, lo, half_hi, half_lo):  # pragma: no cover - numba
    """SKF X-arrangement split of each tapered pair's axial load, in place on ``[sample][3 n_bearing]``:
    S = 0.5 F_r / Y per bearing, A_hi = max(S_hi, S_lo + K), A_lo = K - A_hi (SKF, all load cases).
    The values of a sample are all read (the gather: hi x, hi y, lo x, lo y, K = hi z) before any is
    written, and ``max`` is numpy's (NaN propagates), so this equals the array form bit for bit."""
    p = hi.shape[0]
    a_hi = np.empty(p)
    k = np.empty(p)
    for i in range(flat.shape[0]):
        row = flat[i]
        for q in range(p):
            hx, hy = row[gather[q]], row[gather[p + q]]
            lx, ly = row[gather[2 * p + q]], row[gather[3 * p + q]]
            k[q] = row[gather[4 * p + q]]
            s_hi = math.sqrt(hx * hx + hy * hy) * half_hi[q]
            t = math.sqrt(lx * lx + ly * ly) * half_lo[q] + k[q]
            a_hi[q] = s_hi if (s_hi >= t or math.isnan(s_hi)) else t  # np.maximum
        for q in range(p):
            row[3 * hi[q] + 2] = a_hi[q]
        for q in range(p):
            row[3 * lo[q] + 2] = k[q] - a_hi[q]


def bearing_map_of(cm: Any) -> BearingMap | None:
    """The bearing map of a compiled model (``None`` when its model has no ``geometry:``)."""
    geometry = cm.model.geometry
    if geometry is None:
        return None
    return build_bearing_map(geometry, model_meshes(cm.model), cm.mesh_names)


def step_bearing_forces(bmap: BearingMap, coupling_names: Sequence[str], out: Any) -> FloatArray:
    """Forces on the housing ``[sample][bearing][xyz]`` (N) of one ``StepOutput`` (its mesh-force
    samples; the half-shaft torques, for the bevel thrust, at the end of the step)."""
    torque = None
    if bmap.half_shafts:
        torque = out.coupling_torque_nm[_half_shaft_rows(bmap.half_shafts, tuple(coupling_names))]
    return bearing_forces_from_mesh_forces(bmap, out.mesh_force_n, torque)


@functools.lru_cache(maxsize=32)
def _half_shaft_rows(half_shafts: tuple[str, ...], coupling_names: tuple[str, ...]) -> npt.NDArray[np.intp]:
    """Rows of the half-shaft couplings among ``coupling_names`` (looked up once per model)."""
    return np.array([coupling_names.index(n) for n in half_shafts], dtype=np.intp)
