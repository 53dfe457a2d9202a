"""A plain-Python right-hand side of a transmission_sim driveline, written independently of the
numba kernel, for the LSODA comparison (benchmark ``lsoda``).

It reads the model YAML and the scenario YAML itself (``yaml.safe_load``, no
``transmission_sim.model`` import) and builds ``f(t, y)`` for ``scipy.integrate.solve_ivp`` with the
equations of the element modules (transmission_sim/model/elements/*.py):

- state ``y = [theta_0..theta_{n-1}, omega_0..omega_{n-1}]`` (rad, rad/s), bodies in YAML order;
- engine (004 eq. 21) on the engine body's own angle: ``T_E = T_m + sum A_j sin(o_j theta + p_j)``;
- clutch damper, smoothed (004 eq. 12 with the velocity in the hysteresis terms),
  ``xi(x, s) = 2/pi atan(s x)``, d = theta_a - theta_b, dd = omega_a - omega_b::

      T_c = k2 d + (k2-k1)/2 ((d-phi) xi(d-phi, s) - (d+phi) xi(d+phi, s))
            + H2/2 xi(dd, s_v) + (H2-H1)/4 (xi(d+phi, s)(1 - xi(dd, s_v)) + xi(d-phi, s)(1 + xi(dd, s_v)))

  tau_a = -T_c, tau_b = +T_c (defaults: sigma 1e6, sigma_velocity_s_rad 100);
- shaft: ``T = k d + c dd``, tau_a = -T, tau_b = +T;
- gear mesh, smoothed (004 eq. 14): delta = r_a theta_a - r_b theta_b,
  ``f = delta + ((delta-x_b) xi(delta-x_b, s1) - (delta+x_b) xi(delta+x_b, s1))/2``,
  ``h = 1 + (xi(delta-x_b, s1) - xi(delta+x_b, s1))/2``, ``F = k f + c ddelta h`` with
  ``c = 2 zeta sqrt(k m_e)``, ``m_e = I_a I_b / (I_a r_b^2 + I_b r_a^2)`` (003 eq. 5) or
  ``damping_ns_m``; mean stiffness only (the shipped models have no stiffness harmonics);
  tau_a = -r_a F, tau_b = +r_b F;
- drag (004 eq. 22): ``-c omega`` on its body; relative drag (004 eq. 23): ``t = c (omega_a - omega_b)``,
  tau_a = -t, tau_b = +t; load_torque / viscous_load: ``-(T_L + c omega)``.

The scenario's ``run.sigma_1_m`` overrides every mesh (as ``compile_model(..., sigma_1_m=...)``); its ``run.contact`` is ignored: this reference is the smoothed form, and the lsoda benchmark compiles the kernel smoothed too.
Only the smoothed forms are implemented (LSODA has no event location for the exact forms here).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

import yaml

TWO_OVER_PI = 2.0 / math.pi


@dataclass
class ReferenceModel:
    body_names: list[str]
    inertia: list[float]
    engine_body: int
    mean_torque_nm: float
    harmonics: list[tuple[float, float, float]]  # (order, amplitude N m, phase rad)
    clutches: list[tuple[int, int, float, float, float, float, float, float, float]]
    shafts: list[tuple[int, int, float, float]]
    meshes: list[tuple[int, int, float, float, float, float, float, float]]  # a, b, ra, rb, k, c, xb, s1
    mesh_names: list[str]
    drags: list[tuple[int, float]]
    reldrags: list[tuple[int, int, float]]
    loads: list[tuple[int, float, float]]

    def mesh_index(self, name: str) -> int:
        return self.mesh_names.index(name)

    def rhs(self) -> Callable[[float, list[float]], list[float]]:
        """``f(t, y)`` as a closure over plain Python floats (the fastest plain-Python form)."""
        n = len(self.inertia)
        inv = [1.0 / i for i in self.inertia]
        eb = self.engine_body
        tm = self.mean_torque_nm
        harm = list(self.harmonics)
        clutches = list(self.clutches)
        shafts = list(self.shafts)
        meshes = list(self.meshes)
        drags = list(self.drags)
        reldrags = list(self.reldrags)
        loads = list(self.loads)
        atan = math.atan
        sin = math.sin
        k2pi = TWO_OVER_PI

        def f(t: float, y: Any) -> list[float]:  # noqa: ARG001 - autonomous
            y = y.tolist() if hasattr(y, "tolist") else list(y)
            th = y[:n]
            om = y[n:]
            acc = [0.0] * n
            te = tm
            the = th[eb]
            for o, a, p in harm:
                te += a * sin(o * the + p)
            acc[eb] += te
            for a, b, k1, k2, phi, h1, h2, s, sv in clutches:
                d = th[a] - th[b]
                dv = om[a] - om[b]
                xm = k2pi * atan(s * (d - phi))
                xp = k2pi * atan(s * (d + phi))
                xv = k2pi * atan(sv * dv)
                tc = (k2 * d + 0.5 * (k2 - k1) * ((d - phi) * xm - (d + phi) * xp)
                      + 0.5 * h2 * xv + 0.25 * (h2 - h1) * (xp * (1.0 - xv) + xm * (1.0 + xv)))
                acc[a] -= tc
                acc[b] += tc
            for a, b, k, c in shafts:
                t_s = k * (th[a] - th[b]) + c * (om[a] - om[b])
                acc[a] -= t_s
                acc[b] += t_s
            for a, b, ra, rb, k, c, xb, s1 in meshes:
                d = ra * th[a] - rb * th[b]
                dd = ra * om[a] - rb * om[b]
                xm = k2pi * atan(s1 * (d - xb))
                xp = k2pi * atan(s1 * (d + xb))
                fb = d + 0.5 * ((d - xb) * xm - (d + xb) * xp)
                hc = 1.0 + 0.5 * (xm - xp)
                force = k * fb + c * dd * hc
                acc[a] -= ra * force
                acc[b] += rb * force
            for i, c in drags:
                acc[i] -= c * om[i]
            for a, b, c in reldrags:
                t_r = c * (om[a] - om[b])
                acc[a] -= t_r
                acc[b] += t_r
            for i, tl, c in loads:
                acc[i] -= tl + c * om[i]
            return om + [acc[i] * inv[i] for i in range(n)]

        return f

    def mesh_displacement(self, j: int, y: Any) -> Any:
        """delta of mesh j (m) for a state vector or an (2n, m) array of states."""
        a, b, ra, rb = self.meshes[j][:4]
        return ra * y[a] - rb * y[b]

    def mesh_force(self, j: int, y: Any) -> Any:
        """F of mesh j (N), numpy-vectorised over columns of ``y`` (2n, m)."""
        import numpy as np

        n = len(self.inertia)
        a, b, ra, rb, k, c, xb, s1 = self.meshes[j]
        d = ra * y[a] - rb * y[b]
        dd = ra * y[n + a] - rb * y[n + b]
        xm = TWO_OVER_PI * np.arctan(s1 * (d - xb))
        xp = TWO_OVER_PI * np.arctan(s1 * (d + xb))
        fb = d + 0.5 * ((d - xb) * xm - (d + xb) * xp)
        hc = 1.0 + 0.5 * (xm - xp)
        return k * fb + c * dd * hc


def load_reference(scenario_yaml: str | Path) -> ReferenceModel:
    """Build the reference model from a scenario file without ``base`` (e.g. the default one)."""
    scenario_yaml = Path(scenario_yaml)
    scn = yaml.safe_load(scenario_yaml.read_text())
    if "base" in scn:
        raise ValueError(f"{scenario_yaml}: scenarios with base/overrides are not supported here")
    model = yaml.safe_load((scenario_yaml.parent / scn["model"]).read_text())
    names = [b["name"] for b in model["bodies"]]
    idx = {nm: i for i, nm in enumerate(names)}
    inertia = [float(b["inertia_kg_m2"]) for b in model["bodies"]]
    run = scn.get("run", {})  # run.contact is ignored: this reference is the smoothed form (eq. 12, 14)
    sigma_run = run.get("sigma_1_m")
    clutches, shafts, meshes, mesh_names, drags, reldrags, loads = [], [], [], [], [], [], []
    for c in model["couplings"]:
        kind = c["type"]
        if kind == "clutch_damper":
            clutches.append((idx[c["body_a"]], idx[c["body_b"]], float(c["stage1_stiffness_nm_rad"]),
                             float(c["stage2_stiffness_nm_rad"]), float(c["transition_angle_rad"]),
                             float(c.get("hysteresis1_nm", 0.0)), float(c.get("hysteresis2_nm", 0.0)),
                             float(c.get("sigma", 1.0e6)), float(c.get("sigma_velocity_s_rad", 100.0))))
        elif kind == "shaft":
            shafts.append((idx[c["body_a"]], idx[c["body_b"]], float(c["stiffness_nm_rad"]),
                           float(c.get("damping_nms_rad", 0.0))))
        elif kind == "gear_mesh":
            if c.get("stiffness_harmonics"):
                raise ValueError("reference model: stiffness harmonics are not implemented")
            a, b = idx[c["body_a"]], idx[c["body_b"]]
            ra, rb, k = float(c["base_radius_a_m"]), float(c["base_radius_b_m"]), float(c["stiffness_n_m"])
            if c.get("damping_ns_m") is not None:
                damp = float(c["damping_ns_m"])
            else:
                m_e = inertia[a] * inertia[b] / (inertia[a] * rb**2 + inertia[b] * ra**2)
                damp = 2.0 * float(c.get("damping_ratio", 0.0)) * math.sqrt(k * m_e)
            s1 = float(sigma_run if sigma_run is not None else c.get("sigma_1_m", 1.0e8))
            meshes.append((a, b, ra, rb, k, damp, float(c["half_backlash_m"]), s1))
            mesh_names.append(c["name"])
        elif kind == "drag":
            drags.append((idx[c["body"]], float(c["coefficient_nms_rad"])))
        elif kind == "relative_drag":
            reldrags.append((idx[c["body_a"]], idx[c["body_b"]], float(c["coefficient_nms_rad"])))
        elif kind == "load_torque":
            loads.append((idx[c["body"]], float(c["torque_nm"]), 0.0))
        elif kind == "viscous_load":
            loads.append((idx[c["body"]], 0.0, float(c["coefficient_nms_rad"])))
        else:
            raise ValueError(f"reference model: unknown coupling type {kind!r}")
    eng = scn["engine"]
    harm = [(float(h["order"]), float(h["amplitude_nm"]), float(h.get("phase_rad", 0.0)))
            for h in eng.get("harmonics", [])]
    return ReferenceModel(names, inertia, idx[eng["body"]], float(eng["mean_torque_nm"]), harm,
                          clutches, shafts, meshes, mesh_names, drags, reldrags, loads)
