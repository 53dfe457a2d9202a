"""Shaft geometry of a parallel-shaft gearbox: where shafts, gears and bearings sit (seed 000 eq. 2-3).

The optional top-level ``geometry:`` block of a model file places the torsional model in the
housing so that :mod:`.bearings` can turn mesh forces into bearing reactions (000 "Bearing force
computation"). Nothing here changes the torsional model.

Housing frame (right-handed, m): ``z`` along the shafts (all shafts parallel), ``x`` and ``y`` in
the cross-section. 000 Figure 4 calls the axial direction X and the radial ones Y, Z; here
000 (X, Y, Z) = (z, x, y), a cyclic permutation, so the frame stays right-handed.

YAML (``geometry:`` of the model file, or the top key of a separate file, :func:`load_geometry_file`)::

    geometry:
      description: free text                   # optional
      shafts:                                  # one rigid shaft each (000: bending neglected)
        - name: primary
          x_m: 0.0                             # centre in the housing frame (m)
          y_m: 0.0
          rotation: ccw                        # sense of the bodies' positive rotation seen from +z
          bodies: [ps1, ps2]                   # model bodies on this shaft (coaxial shafts: one entry)
          bevel:                               # optional, the differential only (000 eq. 3)
            side_gear_pitch_radius_m: 0.030
            pressure_angle_rad: 0.3927
            pinion_pitch_cone_angle_rad: 0.5586
            half_shaft_low_z: halfshaft_r      # coupling carrying the half-shaft torque, low-z side
            half_shaft_high_z: halfshaft_l
      gears:                                   # both gears of every gear_mesh of the model
        - {mesh: mesh_1, side: a, shaft: primary, z_m: 0.215}   # side a = body_a (driver), b = body_b
      bearings:                                # exactly two per shaft (000: front and rear)
        - {name: A_ps, shaft: primary, z_m: 0.0, type: radial, locating: false}
        - {name: B_ps, shaft: primary, z_m: 0.245, type: radial, locating: true}
        - {name: C_ss, shaft: upper, z_m: 0.0, type: tapered_x, y_factor: 1.6}

Rules checked at load (each failure a :class:`ModelError` naming the file and key):

- names unique (shafts, bearings); a body on at most one shaft; ``bodies`` known to the model
  when the body names are given; two shafts closer than 0.1 mm are *coaxial*: rejected, list their
  bodies in one shaft (000: "the two primary shafts are considered as a single shaft").
- every gear names a known mesh, shaft and side; every mesh of the model is placed with both sides,
  on two different shafts that turn in opposite senses (external gears). With the mesh objects
  given: the side's body is on that shaft, and the centre distance equals the sum of the pitch
  radii ``r_b / cos(alpha_t)`` of the mesh within 1 % (profile-shifted operating geometry is not
  modelled: the mesh's transverse pressure angle is used for the force split).
- every bearing names a known shaft; each shaft has exactly two bearings (statically determinate,
  000 eq. 2) at least 1 mm apart, of one type: two ``radial`` with exactly one ``locating: true``
  (it takes the whole axial load), or two ``tapered_x`` (a pair in X arrangement, each with its
  axial load factor ``y_factor``; axial split in :mod:`.bearings`).
- a gear outside the bearing span (overhung) is allowed: the same statics give its lever reactions.

Units: positions (m), angles (rad), ``y_factor`` (-). ``rotation`` is ``ccw`` when the bodies'
positive angle turns counter-clockwise seen from +z looking towards -z (right-handed about +z).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

from .errors import ModelError
from .fields import Fields
from .yamlio import read_yaml

__all__ = [
    "BearingGeometry",
    "BevelDifferential",
    "GearPlacement",
    "Geometry",
    "ShaftGeometry",
    "check_meshes",
    "load_geometry",
    "load_geometry_file",
    "pitch_radii_m",
]

COAXIAL_TOL_M = 1.0e-4
"""Two shaft centres closer than this (m) are the same axis."""

MIN_BEARING_SPAN_M = 1.0e-3
"""Smallest distance between the two bearings of a shaft (m)."""

CENTRE_DISTANCE_TOL = 0.01
"""Allowed relative difference between centre distance and the sum of the pitch radii (-)."""


@dataclass(frozen=True)
class BevelDifferential:
    """Bevel gears of the differential (000 eq. 3), on the differential's shaft.

    Attributes:
        side_gear_pitch_radius_m: Pitch radius of a side (half-shaft) gear ``r_p_hs`` (m).
        pressure_angle_rad: Pressure angle ``alpha_c`` of the bevel set (rad).
        pinion_pitch_cone_angle_rad: The ``gamma`` of 000 eq. 3 (rad), read as the pitch-cone angle
            of the differential pinion (planet), so that ``cos(gamma)`` is the sine of the side
            gear's cone angle: the factor of a bevel gear's axial thrust.
        half_shaft_low_z, half_shaft_high_z: Couplings whose torques are the half-shaft torques of
            the side gears on the low-z and the high-z side of the case.
    """

    side_gear_pitch_radius_m: float
    pressure_angle_rad: float
    pinion_pitch_cone_angle_rad: float
    half_shaft_low_z: str
    half_shaft_high_z: str

    @property
    def thrust_per_torque_1_m(self) -> float:
        """``A_hs / |Torque_hs| = 2 tan(alpha_c) cos(gamma) / r_p_hs`` (1/m), 000 eq. 3."""
        return (
            2.0 * math.tan(self.pressure_angle_rad) * math.cos(self.pinion_pitch_cone_angle_rad)
            / self.side_gear_pitch_radius_m
        )  # 000 eq. 3


@dataclass(frozen=True)
class ShaftGeometry:
    """One rigid shaft parallel to z: centre (m), rotation sense, the model bodies on it."""

    name: str
    x_m: float
    y_m: float
    rotation: Literal["ccw", "cw"]
    bodies: tuple[str, ...]
    bevel: BevelDifferential | None = None

    @property
    def spin(self) -> int:
        """+1 when the positive model rotation is right-handed about +z (``ccw``), else -1."""
        return 1 if self.rotation == "ccw" else -1


@dataclass(frozen=True)
class GearPlacement:
    """Gear of side ``a`` (the mesh's body_a, driver) or ``b`` of ``mesh`` on ``shaft`` at ``z_m`` (m)."""

    mesh: str
    side: Literal["a", "b"]
    shaft: str
    z_m: float


@dataclass(frozen=True)
class BearingGeometry:
    """A bearing of ``shaft`` at ``z_m`` (m).

    ``radial``: radial reactions; the ``locating`` one of a shaft also takes the axial load.
    ``tapered_x``: single-row tapered roller bearing of an X-arranged pair, axial load factor
    ``y_factor`` (the catalogue's Y, -).
    """

    name: str
    shaft: str
    z_m: float
    type: Literal["radial", "tapered_x"]
    locating: bool = False
    y_factor: float | None = None


@dataclass(frozen=True)
class Geometry:
    """Shafts, gears and bearings in the housing frame (bearings in model order)."""

    shafts: tuple[ShaftGeometry, ...]
    gears: tuple[GearPlacement, ...]
    bearings: tuple[BearingGeometry, ...]
    file: str = "<dict>"
    path: str = "geometry"
    description: str = ""

    @property
    def bearing_names(self) -> tuple[str, ...]:
        return tuple(b.name for b in self.bearings)

    def shaft(self, name: str) -> ShaftGeometry:
        for s in self.shafts:
            if s.name == name:
                return s
        raise KeyError(name)

    def bearings_of(self, shaft: str) -> tuple[int, int]:
        """Indices (low z, high z) of the two bearings of ``shaft``."""
        idx = [i for i, b in enumerate(self.bearings) if b.shaft == shaft]
        return (idx[0], idx[1]) if self.bearings[idx[0]].z_m < self.bearings[idx[1]].z_m else (idx[1], idx[0])

    def gear(self, mesh: str, side: str) -> GearPlacement:
        for g in self.gears:
            if g.mesh == mesh and g.side == side:
                return g
        raise KeyError((mesh, side))

    def gear_key(self, mesh: str, side: str) -> str:
        """Key path of a gear entry, for error messages."""
        i = next(i for i, g in enumerate(self.gears) if g.mesh == mesh and g.side == side)
        return f"{self.path}.gears[{i}]"


def pitch_radii_m(mesh: Any) -> tuple[float, float, float]:
    """(r_p of body_a, r_p of body_b, alpha_t) of a ``GearMesh``: ``r_p = r_b / cos(alpha_t)``,
    ``alpha_t = atan(tan(alpha_n) / cos(beta))`` (m, m, rad), the split of 000 eq. 1."""
    alpha_t = math.atan(math.tan(mesh.pressure_angle_rad) / math.cos(mesh.helix_angle_rad))
    c = math.cos(alpha_t)
    return mesh.base_radius_a_m / c, mesh.base_radius_b_m / c, alpha_t


def load_geometry_file(
    path: str | Path,
    mesh_names: Sequence[str],
    *,
    meshes: Mapping[str, Any] | None = None,
    body_names: Sequence[str] | None = None,
    coupling_names: Sequence[str] | None = None,
) -> Geometry:
    """Read a separate geometry file whose top-level key is ``geometry:`` (see :func:`load_geometry`)."""
    raw = read_yaml(Path(path))
    f = Fields(raw, str(path), "")
    geo = load_geometry(f.get("geometry"), str(path), mesh_names, meshes=meshes, body_names=body_names,
                        coupling_names=coupling_names)
    f.done()
    assert geo is not None
    return geo


def load_geometry(
    raw: object,
    file: str,
    mesh_names: Sequence[str],
    *,
    meshes: Mapping[str, Any] | None = None,
    body_names: Sequence[str] | None = None,
    coupling_names: Sequence[str] | None = None,
    path: str = "geometry",
) -> Geometry | None:
    """Validate the ``geometry:`` mapping of a model (``None`` -> ``None``: no geometry).

    Args:
        raw: The parsed mapping (or None).
        file: Model file, for error messages.
        mesh_names: Names of the model's ``gear_mesh`` couplings; each must be placed.
        meshes: Optional ``{name: GearMesh}``: also check sides against bodies and centre distances.
        body_names, coupling_names: Optional model names to check ``bodies`` and the half shafts.
        path: Key path of the mapping (``geometry``).

    Raises:
        ModelError: naming ``file`` and the key, e.g. ``geometry.bearings[3].shaft``.
    """
    if raw is None:
        return None
    f = Fields(raw, file, path)
    description = str(f.get("description", "") or "")
    shafts = _shafts(f, body_names, coupling_names)
    shaft_names = [s.name for s in shafts]
    gears = _gears(f, shaft_names, mesh_names)
    bearings = _bearings(f, shaft_names)
    f.done()
    geo = Geometry(tuple(shafts), tuple(gears), tuple(bearings), str(file), path, description)
    check_meshes(geo, mesh_names, meshes)
    _check_bearing_pairs(geo)
    return geo


# --- pieces -------------------------------------------------------------------------------------


def _shafts(f: Fields, body_names: Sequence[str] | None, coupling_names: Sequence[str] | None) -> list[ShaftGeometry]:
    raw = f.sequence("shafts")
    if not raw:
        raise f.error("shafts", "at least one shaft is required")
    out: list[ShaftGeometry] = []
    owner: dict[str, str] = {}
    for i, rs in enumerate(raw):
        sf = f.item("shafts", i, rs)
        name = sf.string("name")
        if name in (s.name for s in out):
            raise sf.error("name", f"duplicate shaft name {name!r}")
        x, y = sf.number("x_m"), sf.number("y_m")
        rotation = sf.choice("rotation", ("ccw", "cw"))
        bodies = sf.sequence("bodies")
        if not bodies:
            raise sf.error("bodies", "at least one body is required")
        for j, b in enumerate(bodies):
            key = f"bodies[{j}]"
            if not isinstance(b, str) or not b:
                raise sf.error(key, f"expected a body name, got {b!r}")
            if body_names is not None and b not in body_names:
                raise sf.error(key, f"unknown body {b!r} (bodies: {', '.join(body_names)})")
            if b in owner:
                raise sf.error(key, f"body {b!r} is already on shaft {owner[b]!r}")
            owner[b] = name
        for s in out:
            if math.hypot(x - s.x_m, y - s.y_m) < COAXIAL_TOL_M:
                raise sf.error("x_m", f"coaxial with shaft {s.name!r}: list the bodies of coaxial shafts in one "
                                      "shaft entry (000: the two primary shafts are one shaft)")
        bevel = _bevel(sf.sub("bevel"), coupling_names) if sf.has("bevel") else None
        sf.done()
        out.append(ShaftGeometry(name, x, y, rotation, tuple(bodies), bevel))  # type: ignore[arg-type]
    return out


def _bevel(bf: Fields, coupling_names: Sequence[str] | None) -> BevelDifferential:
    def coupling(key: str) -> str:
        name = bf.string(key)
        if coupling_names is not None and name not in coupling_names:
            raise bf.error(key, f"unknown coupling {name!r} (couplings: {', '.join(coupling_names)})")
        return name

    bevel = BevelDifferential(
        side_gear_pitch_radius_m=bf.number("side_gear_pitch_radius_m", gt=0.0),
        pressure_angle_rad=bf.number("pressure_angle_rad", gt=0.0, le=0.8),
        pinion_pitch_cone_angle_rad=bf.number("pinion_pitch_cone_angle_rad", gt=0.0, le=1.5),
        half_shaft_low_z=coupling("half_shaft_low_z"),
        half_shaft_high_z=coupling("half_shaft_high_z"),
    )
    if bevel.half_shaft_low_z == bevel.half_shaft_high_z:
        raise bf.error("half_shaft_high_z", f"the same coupling {bevel.half_shaft_high_z!r} on both sides")
    bf.done()
    return bevel


def _gears(f: Fields, shafts: Sequence[str], mesh_names: Sequence[str]) -> list[GearPlacement]:
    out: list[GearPlacement] = []
    for i, rg in enumerate(f.sequence("gears")):
        gf = f.item("gears", i, rg)
        mesh = gf.string("mesh")
        if mesh not in mesh_names:
            raise gf.error("mesh", f"unknown gear mesh {mesh!r} (meshes: {', '.join(mesh_names) or 'none'})")
        side = gf.choice("side", ("a", "b"))
        shaft = gf.string("shaft")
        if shaft not in shafts:
            raise gf.error("shaft", f"unknown shaft {shaft!r} (shafts: {', '.join(shafts)})")
        z = gf.number("z_m")
        gf.done()
        if any(g.mesh == mesh and g.side == side for g in out):
            raise gf.error("side", f"side {side} of mesh {mesh!r} is placed twice")
        out.append(GearPlacement(mesh, side, shaft, z))  # type: ignore[arg-type]
    return out


def _bearings(f: Fields, shafts: Sequence[str]) -> list[BearingGeometry]:
    out: list[BearingGeometry] = []
    raw = f.sequence("bearings")
    if not raw:
        raise f.error("bearings", "at least one bearing pair is required")
    for i, rb in enumerate(raw):
        bf = f.item("bearings", i, rb)
        name = bf.string("name")
        if name in (b.name for b in out):
            raise bf.error("name", f"duplicate bearing name {name!r}")
        shaft = bf.string("shaft")
        if shaft not in shafts:
            raise bf.error("shaft", f"unknown shaft {shaft!r} (shafts: {', '.join(shafts)})")
        z = bf.number("z_m")
        kind = bf.choice("type", ("radial", "tapered_x"))
        if kind == "radial":
            b = BearingGeometry(name, shaft, z, "radial", locating=bf.boolean("locating", False))
        else:
            b = BearingGeometry(name, shaft, z, "tapered_x", y_factor=bf.number("y_factor", gt=0.0))
        bf.done()
        out.append(b)
    return out


def check_meshes(geo: Geometry, mesh_names: Sequence[str], meshes: Mapping[str, Any] | None = None) -> None:
    """Every mesh placed with both sides on two opposite-turning shafts; with ``meshes`` also the
    bodies of the sides and the centre distances (rules in the module docstring)."""
    gears_key = f"{geo.path}.gears"
    for name in mesh_names:
        placed = {g.side: g for g in geo.gears if g.mesh == name}
        for side in ("a", "b"):
            if side not in placed:
                raise ModelError(geo.file, gears_key, f"side {side} of mesh {name!r} is not placed (every gear "
                                                      "mesh needs both gears, or its force is lost)")
        ga, gb = placed["a"], placed["b"]
        sa, sb = geo.shaft(ga.shaft), geo.shaft(gb.shaft)
        if sa.name == sb.name:
            raise ModelError(geo.file, f"{geo.gear_key(name, 'b')}.shaft",
                             f"both gears of mesh {name!r} are on shaft {sa.name!r}")
        if sa.spin == sb.spin:
            raise ModelError(geo.file, f"{geo.gear_key(name, 'b')}.shaft",
                             f"mesh {name!r}: shafts {sa.name!r} and {sb.name!r} both turn {sa.rotation}; "
                             "external gears turn in opposite senses")
        if meshes is None or name not in meshes:
            continue
        m = meshes[name]
        for g, body, s in ((ga, m.body_a, sa), (gb, m.body_b, sb)):
            if body not in s.bodies:
                raise ModelError(geo.file, f"{geo.gear_key(name, g.side)}.shaft",
                                 f"side {g.side} of mesh {name!r} is body {body!r}, which is not on shaft {s.name!r} "
                                 f"(bodies: {', '.join(s.bodies)})")
        ra, rb, _ = pitch_radii_m(m)
        a = math.hypot(sb.x_m - sa.x_m, sb.y_m - sa.y_m)
        if abs(a / (ra + rb) - 1.0) > CENTRE_DISTANCE_TOL:
            raise ModelError(geo.file, f"{geo.gear_key(name, 'b')}.shaft",
                             f"mesh {name!r}: centre distance {a * 1e3:.3f} mm between shafts {sa.name!r} and "
                             f"{sb.name!r} differs from the sum of the pitch radii {(ra + rb) * 1e3:.3f} mm by more "
                             f"than {CENTRE_DISTANCE_TOL:.0%}")


def _check_bearing_pairs(geo: Geometry) -> None:
    for si, s in enumerate(geo.shafts):
        idx = [i for i, b in enumerate(geo.bearings) if b.shaft == s.name]
        skey = f"{geo.path}.shafts[{si}].name"
        if len(idx) != 2:
            raise ModelError(geo.file, skey if not idx else f"{geo.path}.bearings[{idx[-1]}].shaft",
                             f"shaft {s.name!r} has {len(idx)} bearings; exactly two are needed (statically "
                             "determinate shaft, 000 eq. 2)")
        i0, i1 = idx
        b0, b1 = geo.bearings[i0], geo.bearings[i1]
        key1 = f"{geo.path}.bearings[{i1}]"
        if abs(b1.z_m - b0.z_m) < MIN_BEARING_SPAN_M:
            raise ModelError(geo.file, f"{key1}.z_m",
                             f"bearings {b0.name!r} and {b1.name!r} of shaft {s.name!r} are at the same z_m "
                             f"({b0.z_m:g} and {b1.z_m:g} m; need >= {MIN_BEARING_SPAN_M * 1e3:g} mm apart for the "
                             "moment balance)")
        if b0.type != b1.type:
            raise ModelError(geo.file, f"{key1}.type",
                             f"shaft {s.name!r} mixes bearing types {b0.type} and {b1.type}; use two radial "
                             "(one locating) or a tapered_x pair")
        if b0.type == "radial" and b0.locating == b1.locating:
            raise ModelError(geo.file, f"{key1}.locating",
                             f"shaft {s.name!r}: exactly one of its radial bearings must be locating: true "
                             "(it takes the axial load)")
