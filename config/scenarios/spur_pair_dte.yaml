# Seed 001 DTE mechanisms on one spur pair (config/models/spur_pair_supported.yaml): pinion at
# 600 rpm (mesh 200 Hz), 100 N m. The transmission error of the mesh is its deflection plus the
# support displacement (mesh rows `mesh` and `mesh.support`; `indices` reports DTE mean / RMS / p-p).
name: spur_pair_dte
description: >-
  Spur pair with contact-ratio stiffness, tip relief and a compliant wheel support at 600 rpm,
  100 N m: the dynamic transmission error of 001's two DTE mechanisms.
model: ../models/spur_pair_supported.yaml
run:
  duration_s: 0.5
  exchange_step_s: 1.0e-3
  substep_s: 1.0e-5          # mesh mode ~1.9 kHz, 24th stiffness harmonic 4.8 kHz: omega*h <= 0.3
  output_rate_hz: 20000
  contact: exact
  seed: 0
  lockstep_timeout_s: 10.0
engine:
  body: pinion
  mean_torque_nm: 100.0
  harmonics: []
initial:
  speed_rpm: 600.0
  static_equilibrium: true   # mean stiffness, support at x = F / k_s: TE = F (1/k_m + 1/k_s) at t = 0
tcu:
  kind: constant
indices:
  skip_s: 0.1                # the start-up transient (mesh and support modes, damping 0.1 / 0.2)
