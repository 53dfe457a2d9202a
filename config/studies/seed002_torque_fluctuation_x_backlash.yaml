# Seed 002 (Section 3.3, Figure 20) on the 1st-gear bench model, 5th gear pair as in the paper:
# 6 x 6 map of the 5th pair's rattle index and power loss over the 2nd-order torque fluctuation I_dyno*A (A = 150-1500 rad/s^2) and half backlash
# (10-200 um, log). 1.5 s runs, indices after 0.5 s (as seed002_viscosity_x_backlash.yaml). 36 points.
#   tools/ros_env.sh transmission-sim sweep --study config/studies/seed002_torque_fluctuation_x_backlash.yaml --out /tmp/seed002_torque_fluctuation_x_backlash
# ensemble: 5 perturbed members per point (engine mean torque x (1 + k 1e-9), docs/reports_and_sweeps.md):
# rattle is chaotic, so each point reports a mean and a 95 % interval, and a trend is read only
# where the intervals of neighbouring points separate; 5 members keep the grid affordable.
name: seed002_torque_fluctuation_x_backlash
description: >-
  Seed 002, 1st gear bench: 6 x 6 map of the 5th pair's rattle index and power loss over the 2nd-order torque fluctuation I_dyno*A (A = 150-1500 rad/s^2) and half backlash (10-200 um, log), 002 Figure 20.
scenario: ../scenarios/dct_rattle_1st.yaml
mode: grid
ensemble: 5
duration_s: 1.5
set:
  indices.skip_s: 0.5
  engine.ramp.from_scale: 1.0
  engine.ramp.to_scale: 1.0
parameters:
  - path: engine.harmonics[0].amplitude_nm
    values: [150.0, 300.0, 600.0, 900.0, 1200.0, 1500.0]   # I_dyno * A, I_dyno = 1 kg m^2
  - path: model.couplings.gear_5.half_backlash_m
    values: "log:1e-5:2e-4:6"
