# Seed 002 (Section 3.3, Figure 21 along idle-gear inertia) on the 1st-gear bench model, 5th gear pair as in the paper.
# Constant excitation instead of the 90 s ramp: engine.ramp held at scale 0.1 (A = 150 rad/s^2 at
# the dyno), 1.5 s runs, indices after 0.5 s (the idle meshes settle
# within ~0.2 s of the undeflected start; 1 s = 50 cycles analysed, +-10 % chaotic scatter). 6 points.
#   tools/ros_env.sh transmission-sim sweep --study config/studies/seed002_idle_inertia.yaml --out /tmp/seed002_idle_inertia
# ensemble: 10 perturbed members per point (engine mean torque x (1 + k 1e-9), docs/reports_and_sweeps.md):
# rattle is chaotic, so each point reports a mean and a 95 % interval, and a trend is read only
# where the intervals of neighbouring points separate (the runner prints a trend line per pair).
name: seed002_idle_inertia
description: >-
  Seed 002, 1st gear bench, A = 150 rad/s^2: rattle index and power loss over the 5th idle wheel inertia (0.5-2 x of 1.2e-3 kg m^2).
scenario: ../scenarios/dct_rattle_1st.yaml
mode: grid
ensemble: 10
trend: [gear_5.rattle_index_w, overall_rattle_index_sqrt_w]
duration_s: 1.5
set:
  indices.skip_s: 0.5
  engine.ramp.from_scale: 0.1
  engine.ramp.to_scale: 0.1
parameters:
  - path: model.bodies.gear5.inertia_kg_m2
    values: [6.0e-4, 8.4e-4, 1.2e-3, 1.68e-3, 2.04e-3, 2.4e-3]
