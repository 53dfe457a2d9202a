# Seed 002 (Section 3.3, Figure 21) on the 1st-gear bench model, 5th gear pair as in the paper:
# 6 x 6 map of the 5th pair's rattle index and power loss over the 5th idle wheel inertia (0.5-2 x of 1.2e-3 kg m^2, A = 150 rad/s^2) and half backlash
# (10-200 um, log). 1.5 s runs, indices after 0.5 s (as seed002_viscosity_x_backlash.yaml). 36 points.
#   tools/ros_env.sh transmission-sim sweep --study config/studies/seed002_idle_inertia_x_backlash.yaml --out /tmp/seed002_idle_inertia_x_backlash
# ensemble: 5 perturbed members per point (engine mean torque x (1 + k 1e-9), docs/reports_and_sweeps.md):
# rattle is chaotic, so each point reports a mean and a 95 % interval, and a trend is read only
# where the intervals of neighbouring points separate; 5 members keep the grid affordable.
name: seed002_idle_inertia_x_backlash
description: >-
  Seed 002, 1st gear bench: 6 x 6 map of the 5th pair's rattle index and power loss over the 5th idle wheel inertia (0.5-2 x of 1.2e-3 kg m^2, A = 150 rad/s^2) and half backlash (10-200 um, log), 002 Figure 21.
scenario: ../scenarios/dct_rattle_1st.yaml
mode: grid
ensemble: 5
duration_s: 1.5
set:
  indices.skip_s: 0.5
  engine.ramp.from_scale: 0.1
  engine.ramp.to_scale: 0.1
parameters:
  - path: model.bodies.gear5.inertia_kg_m2
    values: [6.0e-4, 8.4e-4, 1.2e-3, 1.68e-3, 2.04e-3, 2.4e-3]
  - path: model.couplings.gear_5.half_backlash_m
    values: "log:1e-5:2e-4:6"
