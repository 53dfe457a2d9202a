"""Energy: conservation without losses, and the balance input work = stored + dissipated."""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import quad

from transmission_sim.model import EngineInput, TcuInput

from .helpers import model, run, simulator, state

IA, IB, RA, RB, K = 0.004, 0.008, 0.03, 0.045, 1.0e7


def test_undamped_backlash_free_gear_pair_conserves_energy_over_1000_periods():
    m = model(
        {"a": IA, "b": IB},
        [{"type": "gear_mesh", "name": "g", "body_a": "a", "body_b": "b", "base_radius_a_m": RA,
          "base_radius_b_m": RB, "stiffness_n_m": K, "half_backlash_m": 0.0}],
    )  # fmt: skip
    m_e = 1.0 / (RA**2 / IA + RB**2 / IB)
    f_n = math.sqrt(K / m_e) / (2 * math.pi)
    periods = 1000
    exchange = 1e-3
    steps = int(math.ceil(periods / f_n / exchange))
    _, sim = simulator(m, exchange=exchange, substep=exchange / 200)
    assert sim.substep_s * 2 * math.pi * f_n < 0.04
    outs = run(sim, steps, initial=state([1e-4 / RA, 0.0], [50.0, 20.0]))

    def energy(theta, omega):
        delta = RA * theta[0] - RB * theta[1]
        return 0.5 * (IA * omega[0] ** 2 + IB * omega[1] ** 2) + 0.5 * K * delta**2

    e0 = energy(np.array([1e-4 / RA, 0.0]), np.array([50.0, 20.0]))
    e = np.array([energy(o.angle_rad, o.speed_rad_s) for o in outs])
    assert steps * exchange * f_n >= periods
    assert np.max(np.abs(e / e0 - 1.0)) < 1e-6


def _balance_model():
    return model(
        {"a": 0.1, "hub": 0.003, "inp": 0.004, "out": 0.01},
        [
            {"type": "clutch_damper", "name": "cl", "body_a": "a", "body_b": "hub", "stage1_stiffness_nm_rad": 300.0,
             "stage2_stiffness_nm_rad": 3000.0, "transition_angle_rad": 0.02, "hysteresis1_nm": 1.0,
             "hysteresis2_nm": 4.0, "sigma": 1.0e4, "sigma_velocity_s_rad": 20.0},
            {"type": "shaft", "name": "sh", "body_a": "hub", "body_b": "inp", "stiffness_nm_rad": 4000.0,
             "damping_nms_rad": 0.05},
            {"type": "gear_mesh", "name": "g", "body_a": "inp", "body_b": "out", "base_radius_a_m": 0.03,
             "base_radius_b_m": 0.045, "stiffness_n_m": 5.0e7, "damping_ratio": 0.05, "half_backlash_m": 5e-5,
             "sigma_1_m": 1.0e6},
            {"type": "drag", "name": "d_inp", "body": "inp", "coefficient_nms_rad": 0.01},
            {"type": "relative_drag", "name": "rd", "body_a": "out", "body_b": "hub", "coefficient_nms_rad": 0.004},
            {"type": "viscous_load", "name": "vl", "body": "out", "coefficient_nms_rad": 0.02},
            {"type": "load_torque", "name": "lt", "body": "out", "torque_nm": 1.5},
        ],
    )  # fmt: skip


def _xi(x, sigma):
    return 2.0 / math.pi * math.atan(sigma * x)  # 004 eq. 11b


def _clutch_static_torque(d, k1=300.0, k2=3000.0, phi=0.02, h1=1.0, h2=4.0, s=1.0e4):
    """004 eq. 12 at zero relative velocity (xi(ddelta) = 0): stiffness terms + the loci mean."""
    stiff = k2 * d + 0.5 * (k2 - k1) * ((d - phi) * _xi(d - phi, s) - (d + phi) * _xi(d + phi, s))
    return stiff + 0.25 * (h2 - h1) * (_xi(d + phi, s) + _xi(d - phi, s))


def _backlash_smoothed(d, xb=5e-5, s=1.0e6):
    return d + 0.5 * ((d - xb) * _xi(d - xb, s) - (d + xb) * _xi(d + xb, s))  # 004 eq. 14


def _stored_energy(theta, omega, m):
    """Kinetic + potential energy, potentials integrated independently from the torque laws."""
    inertia = np.array([b.inertia_kg_m2 for b in m.bodies])
    ke = 0.5 * float(np.sum(inertia * omega**2))
    d1 = theta[0] - theta[1]
    pe_cl = quad(_clutch_static_torque, 0.0, d1, limit=400, epsabs=1e-14)[0]
    pe_sh = 0.5 * 4000.0 * (theta[1] - theta[2]) ** 2
    delta = 0.03 * theta[2] - 0.045 * theta[3]
    pe_g = 5.0e7 * quad(_backlash_smoothed, 0.0, delta, limit=400, epsabs=1e-18)[0]
    return ke + pe_cl + pe_sh + pe_g


def test_energy_balance_input_work_equals_stored_plus_losses():
    m = _balance_model()
    dt = 1e-5
    cm, sim = simulator(m, exchange=dt, substep=dt / 10, rate=1 / dt)
    eng = EngineInput(8.0, [3.0, 6.0], [20.0, 6.0], [0.0, 0.5])
    w0 = 80.0
    y0 = state(np.zeros(4), w0 * cm.rigid_ratio)
    sim.reset(y0)
    e_start = _stored_energy(np.zeros(4), w0 * cm.rigid_ratio, m)
    steps = 4000
    p_in = np.empty(steps + 1)
    p_loss = np.empty(steps + 1)
    p_in[0] = eng.torque_nm(0.0) * w0
    # losses at t = 0: drag, relative drag (out vs hub), loads; no relative motion elsewhere
    r = cm.rigid_ratio
    p_loss[0] = (0.01 * (w0 * r[2]) ** 2 + 0.004 * (w0 * (r[3] - r[1])) ** 2 + 0.02 * (w0 * r[3]) ** 2 + 1.5 * w0 * r[3])
    for k in range(steps):
        o = sim.step(eng, TcuInput())
        p_in[k + 1] = eng.torque_nm(o.angle_rad[0]) * o.speed_rad_s[0]
        p_loss[k + 1] = float(np.sum(o.coupling_loss_power_w))
        # every dissipative element's loss power is >= 0 (the load torque may deliver power)
        dissipative = [i for i, t in enumerate(cm.coupling_types) if t != "load_torque"]
        assert np.all(o.coupling_loss_power_w[dissipative] >= -1e-12)
    w_in = float(np.trapezoid(p_in, dx=dt))
    w_loss = float(np.trapezoid(p_loss, dx=dt))
    e_end = _stored_energy(o.angle_rad, o.speed_rad_s, m)
    assert w_in > 0 and w_loss > 0
    imbalance = w_in - (e_end - e_start) - w_loss
    assert abs(imbalance) < 1e-4 * max(abs(w_in), abs(w_loss)), (w_in, e_end - e_start, w_loss)
