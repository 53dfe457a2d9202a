#!/usr/bin/env python3
"""Re-derive the seed-004 manual-transmission rattle model (6 DOF, 3rd engaged, overdrive unloaded).

The paper (seed 004, "Dynamic Interactions Between Loaded and Unloaded Gear Pairs Under Rattle
Conditions") gives the structure (eq. 1-8), the unloaded-gear inertias and the backlash (Table 4),
the natural frequencies and mode shapes (Table 3) and the clutch/drag trends (Table 5), but not the
inertias, stiffnesses, gear radii, drag coefficients or engine harmonics.  This tool

1. fixes plausible light-truck gear data (teeth, module, pressure angle -> base radii),
2. builds M and K exactly as 004 eq. 7-8, but in the sign convention of docs/internal_api.md
   (every body positive in its driven direction, mesh delta = r_a*theta_a - r_b*theta_b, so the
   off-diagonal mesh terms are -r_a*r_b*k where the paper, with opposite counter-shaft sign, has +),
3. fits I_F, I_H, I_IN, I_CT, I_EO, k_c1, k_s, k_GH, k_GE, k_GU with scipy.optimize.least_squares
   so that the five non-zero natural frequencies and the mode shapes match Table 3,
4. derives the nonlinear / operating parameters (clutch second stage, hysteresis, viscous drags
   from the Table 5 distribution, engine harmonics from the Table 5 clutch dynamic range),
5. prints the fitted table and the Table 3 comparison, and with --write writes
   config/models/mt_3rd_overdrive.yaml (the Table 3 fit is for the overdrive-unloaded model only;
   the unloaded-1st / unloaded-2nd variants swap the unloaded gear radii and inertia, see
   `unloaded_variant_overrides`, and are shipped as scenario overrides).

Everything is deterministic (fixed start point, no randomness), so tests can re-run it.
See docs/seed_004_fit.md for the reasoning behind every choice.

Usage:
    python tools/fit_mt_rattle.py            # print the fit and derived values
    python tools/fit_mt_rattle.py --write    # also write config/models/mt_3rd_overdrive.yaml
    python tools/fit_mt_rattle.py --yaml     # print the model YAML to stdout
"""
from __future__ import annotations

import argparse
import dataclasses
import math
import sys
from pathlib import Path

import numpy as np
from scipy.linalg import eigh
from scipy.optimize import least_squares

REPO = Path(__file__).resolve().parents[1]
MODEL_PATH = REPO / "config" / "models" / "mt_3rd_overdrive.yaml"

BODY_NAMES = ("flywheel", "hub", "input", "counter", "output", "unloaded")
MESH_NAMES = ("headset", "gear_3rd", "gear_unloaded")

# ---------------------------------------------------------------------------------------------
# Paper data (seed 004)
# ---------------------------------------------------------------------------------------------
from transmission_sim.paper.seed004 import TABLE3_SHAPES  # noqa: E402 - 004 Table 3 as printed, one owner
from transmission_sim.paper.seed004 import TABLE3_HZ

TABLE3_FREQ_HZ = np.array(TABLE3_HZ)  #: Table 3: non-zero natural frequencies (Hz), 3rd engaged, OD unloaded.
#: Table 4: unloaded gear inertias (kg m^2) and half backlash x_b (m).
I_UO_OVERDRIVE = 2.0e-4
I_UO_FIRST = 4.0e-4
I_UO_SECOND = 3.5e-4
HALF_BACKLASH_M = 0.05e-3
#: Table 5: mean clutch deflection (deg) vs T_D4 (% of baseline c_4) and the dynamic range (deg).
TABLE5_MEAN_DEG = {100: 3.97, 150: 4.08, 200: 4.27, 220: 4.32, 1000: 6.04}
TABLE5_RANGE_DEG = {100: (0.59, 7.35), 150: (0.72, 7.45), 200: (0.90, 7.65), 220: (0.96, 7.68),
                    1000: (1.92, 10.17)}
#: Drag distribution case I (share of the mean engine torque): T_D1 input, T_D2 counter,
#: T_D3 output, T_D4 unloaded gear relative to the output shaft.  Case II swaps T_D1 and T_D2.
DRAG_SHARES_CASE_1 = {"input": 0.037, "counter": 0.704, "output": 0.185, "unloaded": 0.074}
DRAG_SHARES_CASE_2 = {"input": 0.704, "counter": 0.037, "output": 0.185, "unloaded": 0.074}

# ---------------------------------------------------------------------------------------------
# Chosen data (not in the paper) -- see docs/seed_004_fit.md
# ---------------------------------------------------------------------------------------------
#: Operating point: Table 2's "severe rattle" engine speed.
ENGINE_SPEED_RPM = 950.0
#: V6 four-stroke: 3 firings per crank revolution; eq. 21 harmonics j*Omega_p = crank orders 3j.
FIRING_ORDER = 3
#: Gear geometry: one transverse module and one pressure angle for all pairs on the same
#: centre distance (z_a + z_b = 54 for every pair, module 3 mm -> 81 mm pitch-circle sum).
MODULE_M = 3.0e-3
PRESSURE_ANGLE_RAD = math.radians(20.0)
TEETH = {
    "headset": (20, 34),       # input -> counter, 1.700
    "gear_3rd": (29, 25),      # counter -> output, 0.862 -> 3rd overall 1.466
    "overdrive": (37, 17),     # counter -> unloaded OD gear, 0.459 -> overall 0.781
    "first": (16, 38),         # counter -> unloaded 1st gear, 2.375 -> overall 4.04
    "second": (23, 31),        # counter -> unloaded 2nd gear, 1.348 -> overall 2.29
}

#: Clutch damper (004 eq. 9-12).  Table 5: no second stage up to the 220 % case (max 7.68 deg),
#: second stage in the 1000 % case (max 10.17 deg, "transition") -> 7.68 < phi_11 < 10.17 deg.
TRANSITION_ANGLE_DEG = 8.5
STAGE2_STIFFNESS_FACTOR = 4.0           # k_c2 / k_c1; 10x would tune the stage-2 clutch mode onto the 47.5 Hz firing frequency
#: Hysteresis (full loop widths, N m) of stage 1 / stage 2.  Small against the first-stage
#: spring torque amplitude k_c1 * 3.4 deg, so that the damper still moves (see the doc).
HYSTERESIS1_NM = 2.0
HYSTERESIS2_NM = 4.0
CLUTCH_SIGMA = 1.0e6                    # 004 eq. 11b, the paper's value (1/rad)
#: Damping (not given by 004).  Mesh damping ratio per 003 eq. 5; the input shaft gets a ratio
#: on mode 2 (hub against the gearbox).
MESH_DAMPING_RATIO = 0.05
SHAFT_DAMPING_RATIO = 0.02
#: Engine harmonics: eq. 21 j = 1..N_HARMONICS (crank orders 3j) with T_pj = T_p1 / j**DECAY.
N_HARMONICS = 6
HARMONIC_DECAY = 1.0
#: Phase of every harmonic (rad): pi/2 (cosine).  The run starts from the static equilibrium with
#: no vibration; a sine start (phase 0) kicks the flywheel by T_p1/(I_F*Omega) ~ 16 rad/s and
#: leaves a ~10 deg, lightly damped 15 Hz clutch transient; a cosine start leaves ~3 deg that has
#: decayed within ~1 s (skip_s).
HARMONIC_PHASE_RAD = 0.5 * math.pi
#: Flywheel + clutch cover + crank inertia prior (kg m^2): Table 3 fixes I_F only through the tiny
#: flywheel entry of mode 1 (-0.007), which with the gearbox inertia the other shapes need would
#: ask for ~0.8 kg m^2; the Table 5 clutch range then needs T_p1 ~ I_F * w^2 * 3.4 deg, i.e.
#: ~3000 N m, far above a V6 diesel's 3rd-order gas torque at 950 rpm (~300-500 N m).
I_F_PRIOR = 0.12

#: Fit parameter names, start values (a point in the basin where modes 3, 4, 5 are the input,
#: engaged-output and unloaded-gear modes, as in Table 3) and bounds (plausible ranges, SI).
FIT_PARAMS = ("I_F", "I_H", "I_IN", "I_CT", "I_EO", "k_c1", "k_s", "k_GH", "k_GE", "k_GU")
FIT_START = {"I_F": 0.12, "I_H": 2.5e-3, "I_IN": 8e-4, "I_CT": 4.5e-3, "I_EO": 4.5e-4,
             "k_c1": 45.0, "k_s": 5.0e4, "k_GH": 2.5e8, "k_GE": 3.5e8, "k_GU": 6.0e8}
FIT_BOUNDS = {"I_F": (0.1, 0.5), "I_H": (1e-4, 2e-2), "I_IN": (1e-5, 1e-2), "I_CT": (1e-4, 2e-2),
              "I_EO": (1e-5, 5e-2), "k_c1": (1.0, 2000.0), "k_s": (1e3, 1e5),
              "k_GH": (1e8, 1e9), "k_GE": (1e8, 1e9), "k_GU": (1e8, 1e9)}
# Residual weights of the fit.
W_FREQ = 20.0        # on log(f_model / f_table)
W_SHAPE = 1.0        # on entries (rows H..UO) of max-abs normalised shapes
W_PRIOR = 2.0        # on log(I_F / I_F_PRIOR)
W_HINGE = 20.0       # on entries exceeding (1 - LARGEST_MARGIN) * the Table-3-largest entry
LARGEST_MARGIN = 0.01
#: Table 3 entries compared by size only: mode 5 lists all entries >= 0, which no eigenvector can
#: do (M-orthogonality to the rigid mode needs sum(I_ref*u) = 0 with every I_ref > 0), so the
#: counter-shaft entry (+0.023) cannot be matched in sign.
SIGN_FREE_ENTRIES = ((3, 4),)
#: Shape check used by the report and the tests: per mode, the Table 3 entries with
#: |u| >= SIGNIFICANT (max-abs normalised) must have the model's sign and the same order by size
#: (entries closer than RANK_TIE in the table count as tied).
SIGNIFICANT = 0.1
RANK_TIE = 0.03

def base_radius_m(teeth: int, module_m: float = MODULE_M) -> float:
    """Base-circle radius (m) of a gear with `teeth` teeth at `module_m` / PRESSURE_ANGLE_RAD."""
    return 0.5 * module_m * teeth * math.cos(PRESSURE_ANGLE_RAD)


@dataclasses.dataclass(frozen=True)
class Gears:
    """Base radii (m) of the three meshes: headset, engaged 3rd, unloaded pair."""

    r_hi: float
    r_ho: float
    r_ei: float
    r_eo: float
    r_ui: float
    r_uo: float

    @classmethod
    def for_unloaded(cls, unloaded: str = "overdrive") -> "Gears":
        zhi, zho = TEETH["headset"]
        zei, zeo = TEETH["gear_3rd"]
        zui, zuo = TEETH[unloaded]
        return cls(*(base_radius_m(z) for z in (zhi, zho, zei, zeo, zui, zuo)))

    def rigid_ratios(self) -> np.ndarray:
        """Rigid-body speed of each body per unit engine speed (F, H, IN, CT, EO, UO)."""
        ct = self.r_hi / self.r_ho
        return np.array([1.0, 1.0, 1.0, ct, ct * self.r_ei / self.r_eo, ct * self.r_ui / self.r_uo])


def matrices(p: dict[str, float], gears: Gears, i_uo: float) -> tuple[np.ndarray, np.ndarray]:
    """M and K of 004 eq. 7-8 in the internal_api sign convention (mesh off-diagonals -r_a r_b k)."""
    g = gears
    m = np.diag([p["I_F"], p["I_H"], p["I_IN"], p["I_CT"], p["I_EO"], i_uo])
    k = np.zeros((6, 6))

    def spring(i: int, j: int, kk: float) -> None:
        k[[i, j], [i, j]] += kk
        k[i, j] -= kk
        k[j, i] -= kk

    def mesh(i: int, j: int, ra: float, rb: float, kk: float) -> None:
        k[i, i] += kk * ra * ra
        k[j, j] += kk * rb * rb
        k[i, j] -= kk * ra * rb
        k[j, i] -= kk * ra * rb

    spring(0, 1, p["k_c1"])
    spring(1, 2, p["k_s"])
    mesh(2, 3, g.r_hi, g.r_ho, p["k_GH"])
    mesh(3, 4, g.r_ei, g.r_eo, p["k_GE"])
    mesh(3, 5, g.r_ui, g.r_uo, p["k_GU"])
    return m, k


def modes(p: dict[str, float], gears: Gears, i_uo: float) -> tuple[np.ndarray, np.ndarray]:
    """Non-zero natural frequencies (Hz) and shapes referred to the input side (theta_i/ratio_i),
    each max-abs normalised to +1 (columns), like transmission_sim.model.modal_analysis."""
    m, k = matrices(p, gears, i_uo)
    w2, phi = eigh(k, m)
    ratios = gears.rigid_ratios()
    freqs = np.sqrt(np.clip(w2, 0.0, None)) / (2 * math.pi)
    shapes = phi / ratios[:, None]
    idx = np.argmax(np.abs(shapes), axis=0)
    shapes = shapes / shapes[idx, np.arange(shapes.shape[1])]
    return freqs[1:], shapes[:, 1:]


def normalised_table3() -> np.ndarray:
    """Table 3 shapes, each column max-abs normalised to +1 (same normalisation as `modes`)."""
    t = TABLE3_SHAPES.copy()
    idx = np.argmax(np.abs(t), axis=0)
    return t / t[idx, np.arange(t.shape[1])]


def residuals(x: np.ndarray, gears: Gears) -> np.ndarray:
    """Fit residuals: log frequency errors, shape-entry errors, I_F prior."""
    p = _unpack(x)
    f, s = modes(p, gears, I_UO_OVERDRIVE)
    t = normalised_table3()
    r_f = W_FREQ * np.log(f / TABLE3_FREQ_HZ)
    # scale each model shape so that the entry that is largest in Table 3 is +1 (mode 2: hub and
    # output are within 1.3 % in Table 3, a max-abs normalisation could flip the sign)
    it = np.argmax(np.abs(t), axis=0)
    s = s / s[it, np.arange(5)]
    ds = s - t
    for i, j in SIGN_FREE_ENTRIES:
        ds[i, j] = abs(s[i, j]) - abs(t[i, j])
    r_s = W_SHAPE * ds[1:, :].ravel()          # flywheel row: only the I_F prior (see I_F_PRIOR)
    r_p = W_PRIOR * np.array([math.log(p["I_F"] / I_F_PRIOR)])
    # the Table 3 largest entry must stay the model's largest (by LARGEST_MARGIN)
    over = np.abs(s) - (1.0 - LARGEST_MARGIN)
    over[it, np.arange(5)] = 0.0
    r_h = W_HINGE * np.clip(over, 0.0, None).ravel()
    return np.concatenate([r_f, r_s, r_p, r_h])


def _unpack(x: np.ndarray) -> dict[str, float]:
    return {n: float(math.exp(v)) for n, v in zip(FIT_PARAMS, x)}


@dataclasses.dataclass(frozen=True)
class Fit:
    """Result of `fit`: rounded parameters (the shipped values) and their modes."""

    params: dict[str, float]
    gears: Gears
    freqs_hz: np.ndarray
    shapes: np.ndarray
    cost: float


def fit() -> Fit:
    """Deterministic least-squares fit of the ten free parameters to Table 3 (OD unloaded)."""
    gears = Gears.for_unloaded("overdrive")
    x0 = np.log([FIT_START[n] for n in FIT_PARAMS])
    lb = np.log([FIT_BOUNDS[n][0] for n in FIT_PARAMS])
    ub = np.log([FIT_BOUNDS[n][1] for n in FIT_PARAMS])
    sol = least_squares(residuals, x0, args=(gears,), bounds=(lb, ub), xtol=1e-12, ftol=1e-12,
                        gtol=1e-12, max_nfev=20000)
    p = {n: float(f"{v:.4g}") for n, v in _unpack(sol.x).items()}   # shipped: 4 significant digits
    f, s = modes(p, gears, I_UO_OVERDRIVE)
    return Fit(params=p, gears=gears, freqs_hz=f, shapes=s, cost=float(sol.cost))


def shape_agreement(shapes: np.ndarray) -> list[dict[str, object]]:
    """Per mode: significant Table 3 entries, whether signs agree and whether the size order agrees."""
    t = normalised_table3()
    out = []
    for j in range(t.shape[1]):
        sig = [i for i in range(6) if abs(t[i, j]) >= SIGNIFICANT and (i, j) not in SIGN_FREE_ENTRIES]
        sign_ok = all(np.sign(shapes[i, j]) == np.sign(t[i, j]) for i in sig)
        rank_ok = True
        for a in sig:
            for b in sig:
                if abs(t[a, j]) > abs(t[b, j]) + RANK_TIE and not abs(shapes[a, j]) > abs(shapes[b, j]):
                    rank_ok = False
        im = int(np.argmax(np.abs(shapes[:, j])))
        largest_ok = abs(t[im, j]) >= np.abs(t[:, j]).max() - RANK_TIE and shapes[im, j] > 0 and t[im, j] > 0
        out.append({"mode": j + 1, "entries": [BODY_NAMES[i] for i in sig], "sign": sign_ok,
                    "rank": rank_ok, "largest": largest_ok})
    return out


# ---------------------------------------------------------------------------------------------
# Operating point, drags, clutch, engine
# ---------------------------------------------------------------------------------------------
def engine_speed_rad_s() -> float:
    return ENGINE_SPEED_RPM * 2.0 * math.pi / 60.0


def mean_engine_torque_baseline(params: dict[str, float]) -> float:
    """T_m (N m) = k_c1 * mean clutch deflection of Table 5 (3.97 deg at 100 % T_D4)."""
    return params["k_c1"] * math.radians(TABLE5_MEAN_DEG[100])


def drag_coefficients(params: dict[str, float], gears: Gears, shares: dict[str, float],
                      t_mean_nm: float) -> dict[str, float]:
    """Viscous drag coefficients (N m s/rad) from the shares of the mean engine torque (power
    shares referred to the engine): c_i = share_i * T_m * w_F / w_i**2 for input / counter /
    output (004 eq. 22) and c_4 = share_4 * T_m * w_F / (w_UO - w_EO)**2 (eq. 23)."""
    w_f = engine_speed_rad_s()
    w = gears.rigid_ratios() * w_f
    return {
        "input": shares["input"] * t_mean_nm * w_f / w[2] ** 2,
        "counter": shares["counter"] * t_mean_nm * w_f / w[3] ** 2,
        "output": shares["output"] * t_mean_nm * w_f / w[4] ** 2,
        "unloaded": shares["unloaded"] * t_mean_nm * w_f / (w[5] - w[4]) ** 2,
    }


def balancing_torque(gears: Gears, c: dict[str, float]) -> float:
    """Mean engine torque (N m) that balances the drags at the operating speed (no vehicle load)."""
    w_f = engine_speed_rad_s()
    w = gears.rigid_ratios() * w_f
    p = c["input"] * w[2] ** 2 + c["counter"] * w[3] ** 2 + c["output"] * w[4] ** 2 \
        + c["unloaded"] * (w[5] - w[4]) ** 2
    return p / w_f


def clutch_response_per_nm(params: dict[str, float], gears: Gears, omega: float) -> float:
    """Undamped linear clutch deflection (rad) per N m of flywheel torque at frequency omega."""
    m, k = matrices(params, gears, I_UO_OVERDRIVE)
    f = np.zeros(6)
    f[0] = 1.0
    x = np.linalg.solve(k - omega**2 * m, f)
    return float(x[0] - x[1])


def harmonic_amplitudes(params: dict[str, float], gears: Gears) -> list[tuple[int, float]]:
    """(crank order, amplitude N m) of eq. 21 with T_p1 set so that the linear clutch deflection
    has the peak-to-peak of Table 5's baseline dynamic range (7.35 - 0.59 deg), phases 0."""
    w_e = engine_speed_rad_s()
    js = np.arange(1, N_HARMONICS + 1)
    rel = js.astype(float) ** -HARMONIC_DECAY
    h = np.array([clutch_response_per_nm(params, gears, FIRING_ORDER * j * w_e) for j in js])
    t = np.linspace(0.0, 2 * math.pi / (FIRING_ORDER * w_e), 4001)
    d = (rel[:, None] * h[:, None]
         * np.sin(FIRING_ORDER * js[:, None] * w_e * t[None, :] + HARMONIC_PHASE_RAD)).sum(0)
    lo, hi = TABLE5_RANGE_DEG[100]
    t_p1 = math.radians(hi - lo) / (d.max() - d.min())
    return [(int(FIRING_ORDER * j), float(f"{t_p1 * r:.4g}")) for j, r in zip(js, rel)]


def shaft_damping(params: dict[str, float], gears: Gears) -> float:
    """Input-shaft damping (N m s/rad): ratio SHAFT_DAMPING_RATIO on hub vs gearbox (mode 2)."""
    iref = referred_inertias(params, gears, I_UO_OVERDRIVE)
    i_h, i_gb = iref[1], iref[2:].sum()
    return 2.0 * SHAFT_DAMPING_RATIO * math.sqrt(params["k_s"] * i_h * i_gb / (i_h + i_gb))


def referred_inertias(p: dict[str, float], gears: Gears, i_uo: float) -> np.ndarray:
    """Body inertias referred to the engine side (kg m^2): I_i * ratio_i**2."""
    m, _ = matrices(p, gears, i_uo)
    return np.diag(m) * gears.rigid_ratios() ** 2


@dataclasses.dataclass(frozen=True)
class Derived:
    """Everything shipped in the model and scenarios, derived from the fit."""

    fit: Fit
    t_mean_nm: float
    drag: dict[str, float]
    drag_case_2: dict[str, float]
    harmonics: list[tuple[int, float]]
    shaft_damping_nms_rad: float
    clutch: dict[str, float]


def _sig(v: float, n: int = 6) -> float:
    return float(f"{v:.{n}g}")


def derive(res: Fit | None = None) -> Derived:
    """Fit (if not given) and derive the nonlinear / operating parameters."""
    res = res or fit()
    p, g = res.params, res.gears
    t_m0 = mean_engine_torque_baseline(p)
    drag = {k: _sig(v) for k, v in drag_coefficients(p, g, DRAG_SHARES_CASE_1, t_m0).items()}
    drag2 = {k: _sig(v) for k, v in drag_coefficients(p, g, DRAG_SHARES_CASE_2, t_m0).items()}
    t_m = _sig(balancing_torque(g, drag))
    clutch = {
        "stage1_stiffness_nm_rad": p["k_c1"],
        "stage2_stiffness_nm_rad": _sig(STAGE2_STIFFNESS_FACTOR * p["k_c1"], 4),
        "transition_angle_rad": _sig(math.radians(TRANSITION_ANGLE_DEG)),
        "hysteresis1_nm": HYSTERESIS1_NM,
        "hysteresis2_nm": HYSTERESIS2_NM,
        "sigma": CLUTCH_SIGMA,
    }
    return Derived(fit=res, t_mean_nm=t_m, drag=drag, drag_case_2=drag2,
                   harmonics=harmonic_amplitudes(p, g), shaft_damping_nms_rad=_sig(shaft_damping(p, g), 4),
                   clutch=clutch)


def unloaded_variant_overrides(d: Derived, unloaded: str) -> dict[str, float]:
    """Scenario overrides turning the OD-unloaded model into the unloaded-1st / 2nd model.

    The Table 3 fit holds for the OD-unloaded model only; the variants keep every fitted value and
    swap the unloaded gear pair (teeth, base radii) and the unloaded inertia (Table 4).  The
    unloaded-gear bearing drag keeps its coefficient c_4 (same bearing); the mean engine torque is
    re-balanced for the new relative speed (1st/2nd turn slower than the output shaft: 'push').
    """
    inertia = {"first": I_UO_FIRST, "second": I_UO_SECOND}[unloaded]
    g = Gears.for_unloaded(unloaded)
    za, zb = TEETH[unloaded]
    return {
        "model.bodies.unloaded.inertia_kg_m2": inertia,
        "model.couplings.gear_unloaded.teeth_a": za,
        "model.couplings.gear_unloaded.teeth_b": zb,
        "model.couplings.gear_unloaded.base_radius_a_m": _sig(g.r_ui),
        "model.couplings.gear_unloaded.base_radius_b_m": _sig(g.r_uo),
        "engine.mean_torque_nm": _sig(balancing_torque(g, d.drag)),
    }


def td4_overrides(d: Derived, percent: int) -> dict[str, float]:
    """Overrides for c_4 at `percent` % of baseline (Table 5), engine mean torque re-balanced."""
    c = dict(d.drag)
    c["unloaded"] = _sig(d.drag["unloaded"] * percent / 100.0)
    return {"model.couplings.drag_unloaded.coefficient_nms_rad": c["unloaded"],
            "engine.mean_torque_nm": _sig(balancing_torque(d.fit.gears, c))}


def drag_case_2_overrides(d: Derived) -> dict[str, float]:
    """Overrides for drag case II (T_D1 and T_D2 shares swapped); the total is unchanged."""
    return {"model.couplings.drag_input.coefficient_nms_rad": d.drag_case_2["input"],
            "model.couplings.drag_counter.coefficient_nms_rad": d.drag_case_2["counter"],
            "engine.mean_torque_nm": _sig(balancing_torque(d.fit.gears, d.drag_case_2))}


# ---------------------------------------------------------------------------------------------
# YAML output (written as text so that the comments survive)
# ---------------------------------------------------------------------------------------------
def yfloat(v: float) -> str:
    """A float YAML 1.1 (PyYAML) reads back as a float: always with a '.' in the mantissa."""
    s = f"{v:.6g}"
    if "e" in s:
        mant, exp = s.split("e")
        if "." not in mant:
            mant += ".0"
        return f"{mant}e{int(exp):+03d}"
    if "." not in s and "inf" not in s and "nan" not in s:
        s += ".0"
    return s


def model_yaml(d: Derived) -> str:
    """Text of config/models/mt_3rd_overdrive.yaml."""
    p, g = d.fit.params, d.fit.gears
    r = g.rigid_ratios()
    c = d.clutch
    f = d.fit.freqs_hz
    zh, ze, zu = TEETH["headset"], TEETH["gear_3rd"], TEETH["overdrive"]
    mesh = lambda name, a, b, ra, rb, z, k, note: (  # noqa: E731
        f"  - {{type: gear_mesh, name: {name}, body_a: {a}, body_b: {b},   # {note}\n"
        f"     base_radius_a_m: {yfloat(ra)}, base_radius_b_m: {yfloat(rb)}, teeth_a: {z[0]}, teeth_b: {z[1]},\n"
        f"     stiffness_n_m: {yfloat(k)}, damping_ratio: {yfloat(MESH_DAMPING_RATIO)},\n"
        f"     half_backlash_m: {yfloat(HALF_BACKLASH_M)}, stiffness_harmonics: [], contact: smoothed, sigma_1_m: 1.0e+10}}\n")
    return (
        "# Seed 004: 6-DOF light-truck manual transmission, 3rd gear engaged, overdrive gear unloaded\n"
        "# (004 Figure 1, eq. 1-8 linear part, eq. 9-23 nonlinear part).\n"
        "# GENERATED by tools/fit_mt_rattle.py --write; do not edit by hand (tests compare).\n"
        "# Reproduces 004 Table 3 (natural frequencies / mode shapes, 3rd engaged, OD unloaded):\n"
        f"#   model {', '.join(f'{x:.0f}' for x in f)} Hz vs Table 3 "
        f"{', '.join(f'{x:.0f}' for x in TABLE3_FREQ_HZ)} Hz.\n"
        "# Inertias I_F..I_EO and stiffnesses k_c1, k_s, k_GH, k_GE, k_GU are fitted to Table 3; I_UO and\n"
        "# x_b are Table 4; gear data, clutch second stage, hysteresis and drags are chosen/derived as in\n"
        "# docs/seed_004_fit.md (module 3 mm, 20 deg, base radius = m*z*cos(20 deg)/2).\n"
        f"# Rigid ratios (body speed / engine speed): counter {r[3]:.4f}, output {r[4]:.4f} (3rd overall "
        f"{1 / r[4]:.3f}), unloaded OD {r[5]:.4f} (OD overall {1 / r[5]:.3f}).\n"
        f"# Drags: case I shares of the mean engine torque at {ENGINE_SPEED_RPM:.0f} rpm (T_D1..4 = 3.7/70.4/18.5/7.4 %),\n"
        f"# mean engine torque {d.t_mean_nm:.4g} N m = k_c1 * 3.97 deg (Table 5 baseline clutch deflection).\n"
        "name: mt_3rd_overdrive\n"
        "description: >-\n"
        "  Seed 004 6-DOF manual transmission (flywheel, clutch hub, input shaft + headset driver,\n"
        "  counter shaft cluster, 3rd gear + output shaft, unloaded overdrive gear), 3rd engaged.\n"
        'source: "seed 004, eq. 1-23, Table 3 (fit), Table 4 (I_UO, x_b), Table 5 (clutch, drag)"\n'
        "bodies:\n"
        f"  - {{name: flywheel, inertia_kg_m2: {yfloat(p['I_F'])}}}    # I_F flywheel + clutch pad (+ crank)\n"
        f"  - {{name: hub, inertia_kg_m2: {yfloat(p['I_H'])}}}     # I_H clutch hub / disc\n"
        f"  - {{name: input, inertia_kg_m2: {yfloat(p['I_IN'])}}}   # I_IN input shaft + headset driver\n"
        f"  - {{name: counter, inertia_kg_m2: {yfloat(p['I_CT'])}}} # I_CT counter shaft cluster (own shaft)\n"
        f"  - {{name: output, inertia_kg_m2: {yfloat(p['I_EO'])}}}  # I_EO 3rd gear + output shaft (own shaft)\n"
        f"  - {{name: unloaded, inertia_kg_m2: {yfloat(I_UO_OVERDRIVE)}}}  # I_UO overdrive gear, Table 4\n"
        "couplings:\n"
        "  - {type: clutch_damper, name: clutch, body_a: flywheel, body_b: hub,   # 004 eq. 9-12\n"
        f"     stage1_stiffness_nm_rad: {yfloat(c['stage1_stiffness_nm_rad'])}, "
        f"stage2_stiffness_nm_rad: {yfloat(c['stage2_stiffness_nm_rad'])},\n"
        f"     transition_angle_rad: {yfloat(c['transition_angle_rad'])},    # {TRANSITION_ANGLE_DEG} deg\n"
        f"     hysteresis1_nm: {yfloat(c['hysteresis1_nm'])}, hysteresis2_nm: {yfloat(c['hysteresis2_nm'])}, "
        f"sigma: {yfloat(c['sigma'])}}}\n"
        "  - {type: shaft, name: input_shaft, body_a: hub, body_b: input,\n"
        f"     stiffness_nm_rad: {yfloat(p['k_s'])}, damping_nms_rad: {yfloat(d.shaft_damping_nms_rad)}}}"
        f"   # k_s; damping ratio {SHAFT_DAMPING_RATIO} on mode 2\n"
        + mesh("headset", "input", "counter", g.r_hi, g.r_ho, zh, p["k_GH"], "k_GH, R_HI/R_HO")
        + mesh("gear_3rd", "counter", "output", g.r_ei, g.r_eo, ze, p["k_GE"], "k_GE, R_EI/R_EO (engaged)")
        + mesh("gear_unloaded", "counter", "unloaded", g.r_ui, g.r_uo, zu, p["k_GU"], "k_GU, R_UI/R_UO (unloaded OD)")
        + f"  - {{type: drag, name: drag_input, body: input, coefficient_nms_rad: {yfloat(d.drag['input'])}}}       # T_D1, eq. 22a\n"
        f"  - {{type: drag, name: drag_counter, body: counter, coefficient_nms_rad: {yfloat(d.drag['counter'])}}}   # T_D2, eq. 22b\n"
        f"  - {{type: drag, name: drag_output, body: output, coefficient_nms_rad: {yfloat(d.drag['output'])}}}     # T_D3, eq. 22c\n"
        "  - {type: relative_drag, name: drag_unloaded, body_a: unloaded, body_b: output,        # T_D4, eq. 23\n"
        f"     coefficient_nms_rad: {yfloat(d.drag['unloaded'])}}}\n"
    )


#: Scenario files written by --write: name -> (header comment lines, overrides or None for the base).
def scenario_texts(d: Derived) -> dict[str, str]:
    """Text of every shipped config/scenarios/mt_rattle_*.yaml."""
    harm = "".join(f"    - {{order: {o}, amplitude_nm: {yfloat(a)}, phase_rad: {yfloat(_sig(HARMONIC_PHASE_RAD))}}}\n"
                   for o, a in d.harmonics)
    base = (
        "# Seed 004 reduced model (no driveline): 3rd gear engaged, overdrive unloaded, drag case I,\n"
        "# T_D4 at 100 %. Reproduces 004 Table 3 (modes) and Table 5 row '100 % (Baseline)' clutch motion\n"
        "# (mean deflection 3.97 deg, dynamic range 0.59-7.35 deg). It does NOT rattle: Table 4's overdrive\n"
        "# row and Table 5's impacts are out of its reach (docs/seed_004_fit.md); the vehicle model\n"
        "# mt_rattle_3rd_vehicle_950rpm.yaml (the default demo) is the one that rattles as the truck does.\n"
        "# GENERATED by tools/fit_mt_rattle.py --write; see docs/seed_004_fit.md.\n"
        "name: mt_rattle_3rd_overdrive\n"
        "description: >-\n"
        "  Seed 004 drive rattle, 3rd engaged, OD unloaded, 950 rpm, engine mean torque balancing the\n"
        "  viscous drags (no vehicle load), V6 diesel firing harmonics (orders 3, 6, ...).\n"
        "model: ../models/mt_3rd_overdrive.yaml\n"
        "run:\n"
        "  duration_s: 3.0\n"
        "  exchange_step_s: 1.0e-3\n"
        "  substep_s: 1.0e-5          # RK4: omega_max*h = 2*pi*7.6 kHz*1e-5 = 0.48, well inside stability\n"
        "  output_rate_hz: 20000\n"
        "  # contact: exact = 004 eq. 13 with the contact instants located inside the substep. At\n"
        "  # dt = 1e-5 it converges on the rattle indices, while the smoothed eq. 14 does not at any\n"
        "  # sigma_1 >= 1e9 (docs/benchmarks.md, contact table); smoothed needs dt <= 5e-6.\n"
        "  contact: exact\n"
        "  # sigma_1 (1/m), used with --set run.contact=smoothed: the unloaded OD gear carries only\n"
        "  # T_D4/R_UO ~ 20 N, a static mesh deflection of ~3e-8 m; width 1/sigma = 1e-10 m and a\n"
        "  # spurious force k/(pi*sigma) ~ 0.02 N at the contact point (sigma = 1e8 would give ~2 N).\n"
        "  sigma_1_m: 1.0e+10\n"
        "  seed: 0\n"
        "  lockstep_timeout_s: 10.0\n"
        "engine:\n"
        "  body: flywheel\n"
        f"  mean_torque_nm: {yfloat(d.t_mean_nm)}   # = sum of the viscous drags at 950 rpm (k_c1 * 3.97 deg)\n"
        f"  # 004 eq. 21, firing frequency = 3rd crank order (V6 four-stroke); {N_HARMONICS} of the 24\n"
        f"  # harmonics, T_pj = T_p1 / j, T_p1 set for Table 5's 0.59-7.35 deg clutch range (linear);\n"
        "  # phase pi/2 (cosine) so the start from static equilibrium does not kick the flywheel speed.\n"
        "  harmonics:\n" + harm +
        "initial:\n"
        f"  speed_rpm: {ENGINE_SPEED_RPM:.0f}            # Table 2 'severe rattle' speed\n"
        "  static_equilibrium: true\n"
        "tcu:\n"
        "  kind: constant\n"
        "  command: {engine_torque_request_nm: .nan, throttle: 0.2, brake_pressure_pa: 0.0,\n"
        "            clutches: {}, sleeves: {}}\n"
        "housing:\n"
        "  frf: ../frf/synthetic_mt_housing.yaml\n"
        "  output_rate_hz: 20000\n"
        "indices:\n"
        "  skip_s: 1.0                # clutch-mode (15 Hz) start-up transient\n"
    )

    def variant(name: str, header: str, overrides: dict[str, float], desc: str) -> str:
        lines = "".join(f'  "{k}": {v if isinstance(v, int) else yfloat(v)}\n' for k, v in overrides.items())
        return (header + "# GENERATED by tools/fit_mt_rattle.py --write; see docs/seed_004_fit.md.\n"
                f"name: {name}\ndescription: {desc!r}\n"
                "base: mt_rattle_3rd_overdrive.yaml\noverrides:\n" + lines)

    out = {"mt_rattle_3rd_overdrive": base}
    for unl, row in (("first", "1st"), ("second", "2nd")):
        name = f"mt_rattle_3rd_unloaded_{row}"
        zu = TEETH[unl]
        out[name] = variant(name, (
            f"# Seed 004 variant: 3rd gear engaged, {row} gear unloaded instead of the overdrive.\n"
            f"# Reproduces 004 Table 4 row '{row}' (I_UO = {yfloat({'first': I_UO_FIRST, 'second': I_UO_SECOND}[unl])} kg m^2).\n"
            f"# The {row} gear ({zu[0]}/{zu[1]} teeth) turns slower than the output shaft, so T_D4 'pushes'\n"
            "# (004 Figure 3a). The Table 3 fit is for the OD-unloaded model only: this variant keeps all\n"
            "# fitted values and swaps the unloaded gear radii / teeth / inertia; c_4 is kept (same bearing)\n"
            "# and the engine mean torque re-balanced for the new relative speed.\n"), unloaded_variant_overrides(d, unl),
            f"Seed 004, 3rd engaged, {row} gear unloaded (Table 4 row {row})")
    for pct in (150, 200, 220, 1000):
        name = f"mt_rattle_td4_{pct}"
        lo, hi = TABLE5_RANGE_DEG[pct]
        out[name] = variant(name, (
            f"# Seed 004 variant: viscous drag c_4 (T_D4, unloaded OD gear vs output shaft) at {pct} % of\n"
            f"# baseline. Reproduces 004 Table 5 row '{pct} %' (clutch mean {TABLE5_MEAN_DEG[pct]} deg, "
            f"range {lo}-{hi} deg).\n"
            "# Engine mean torque re-balanced to the larger drag (no vehicle load in the model).\n"), td4_overrides(d, pct),
            f"Seed 004, 3rd engaged, OD unloaded, c_4 at {pct} % (Table 5)")
    out["mt_rattle_drag_case_1"] = variant("mt_rattle_drag_case_1", (
        "# Seed 004 drag distribution case I (T_D1/T_D2/T_D3/T_D4 = 3.7/70.4/18.5/7.4 % of the mean\n"
        "# torque) = the baseline; reproduces 004 Figure 5 (clutch torque and mesh forces, case I).\n"), {},
        "Seed 004 drag distribution case I (= baseline)")
    out["mt_rattle_drag_case_2"] = variant("mt_rattle_drag_case_2", (
        "# Seed 004 drag distribution case II: T_D1 and T_D2 swapped (70.4 / 3.7 %), total unchanged;\n"
        "# reproduces 004 Figure 7 (higher drag on the input: double-sided impacts expected).\n"), drag_case_2_overrides(d),
        "Seed 004 drag distribution case II (T_D1/T_D2 swapped)")
    out["mt_rattle_drag_case_1"] = out["mt_rattle_drag_case_1"].replace("overrides:\n", "overrides: {}\n")
    return out


SCENARIO_DIR = REPO / "config" / "scenarios"


def write_all(d: Derived) -> list[Path]:
    """Write the model and every scenario file; returns the paths."""
    MODEL_PATH.parent.mkdir(parents=True, exist_ok=True)
    SCENARIO_DIR.mkdir(parents=True, exist_ok=True)
    MODEL_PATH.write_text(model_yaml(d))
    paths = [MODEL_PATH]
    for name, text in scenario_texts(d).items():
        p = SCENARIO_DIR / f"{name}.yaml"
        p.write_text(text)
        paths.append(p)
    return paths


def report(d: Derived) -> str:
    """Human-readable fit table and Table 3 comparison."""
    res = d.fit
    p, g = res.params, res.gears
    r = g.rigid_ratios()
    t = normalised_table3()
    lines = ["Gear data (module 3 mm, 20 deg): "
             + ", ".join(f"{k} {a}/{b}" for k, (a, b) in TEETH.items()),
             f"  base radii (mm): HI {g.r_hi*1e3:.2f} HO {g.r_ho*1e3:.2f} EI {g.r_ei*1e3:.2f} "
             f"EO {g.r_eo*1e3:.2f} UI {g.r_ui*1e3:.2f} UO {g.r_uo*1e3:.2f}",
             f"  ratios: headset {1/r[3]:.3f}, 3rd overall {1/r[4]:.3f}, OD overall {1/r[5]:.3f}",
             "", "Fitted parameters (fit cost %.4g):" % res.cost]
    units = {"I": "kg m^2", "k_c1": "N m/rad", "k_s": "N m/rad"}
    for n in FIT_PARAMS:
        u = units.get(n, units["I"] if n.startswith("I") else "N/m")
        lo, hi = FIT_BOUNDS[n]
        lines.append(f"  {n:5s} = {p[n]:.4g} {u}   (bounds {lo:g}..{hi:g})")
    lines.append(f"  I_UO  = {I_UO_OVERDRIVE:g} kg m^2 (Table 4, fixed)")
    iref = referred_inertias(p, g, I_UO_OVERDRIVE)
    lines.append("  engine-side inertias (kg m^2): " + ", ".join(f"{b} {v:.3g}" for b, v in zip(BODY_NAMES, iref)))
    lines += ["", "Natural frequencies (Hz):  Table 3 | model | error"]
    for ft, fm in zip(TABLE3_FREQ_HZ, res.freqs_hz):
        lines.append(f"  {ft:8.0f} | {fm:8.1f} | {100*(fm/ft-1):+6.2f} %")
    lines += ["", "Mode shapes (referred to the input side, max-abs normalised): Table 3 / model"]
    lines.append("  body      " + "".join(f"   mode {j+1:<9d}" for j in range(5)))
    for i, b in enumerate(BODY_NAMES):
        lines.append(f"  {b:9s} " + "".join(f" {t[i,j]:+6.3f}/{res.shapes[i,j]:+6.3f} " for j in range(5)))
    lines.append("")
    for a in shape_agreement(res.shapes):
        lines.append(f"  mode {a['mode']}: largest entry {'ok' if a['largest'] else 'DIFFERS'}, significant "
                     f"entries {a['entries']}: sign {'ok' if a['sign'] else 'DIFFERS'}, rank "
                     f"{'ok' if a['rank'] else 'DIFFERS'}")
    lines += ["", "Derived:",
              f"  mean engine torque T_m = {d.t_mean_nm:.4g} N m (k_c1 * 3.97 deg)",
              "  drag case I (N m s/rad): " + ", ".join(f"{k} {v:.4g}" for k, v in d.drag.items()),
              "  drag case II (N m s/rad): " + ", ".join(f"{k} {v:.4g}" for k, v in d.drag_case_2.items()),
              "  clutch: " + ", ".join(f"{k} {v:.4g}" for k, v in d.clutch.items()),
              "  engine harmonics (order, N m): " + ", ".join(f"({o}, {a:.4g})" for o, a in d.harmonics),
              f"  input shaft damping {d.shaft_damping_nms_rad:.4g} N m s/rad"]
    w = g.rigid_ratios() * engine_speed_rad_s()
    t_d4 = d.drag["unloaded"] * (w[5] - w[4])
    lines.append(f"  T_D4 = {t_d4:.4g} N m on the OD gear -> mean OD mesh force {t_d4 / g.r_uo:.3g} N "
                 "(Table 4: 172 N)")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--write", action="store_true", help=f"write {MODEL_PATH.relative_to(REPO)}")
    ap.add_argument("--yaml", action="store_true", help="print the model YAML")
    args = ap.parse_args(argv)
    d = derive()
    if args.yaml:
        print(model_yaml(d))
    else:
        print(report(d))
    if args.write:
        for p in write_all(d):
            print(f"wrote {p.relative_to(REPO)}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
