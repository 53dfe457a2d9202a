# Seed 002 (Section 3.3, Figure 20 along torque fluctuation) on the 1st-gear bench model, 5th gear pair as in the paper.
# Constant excitation instead of the 90 s ramp: engine.ramp held at scale 1 and the harmonic amplitude
# swept, 1.5 s runs, indices after 0.5 s (the idle meshes settle
# within ~0.2 s of the undeflected start; 1 s = 50 cycles analysed, +-10 % chaotic scatter). 6 points.
#   tools/ros_env.sh transmission-sim sweep --study config/studies/seed002_torque_fluctuation.yaml --out /tmp/seed002_torque_fluctuation
# ensemble: 10 perturbed members per point (engine mean torque x (1 + k 1e-9), docs/reports_and_sweeps.md):
# rattle is chaotic, so each point reports a mean and a 95 % interval, and a trend is read only
# where the intervals of neighbouring points separate (the runner prints a trend line per pair).
name: seed002_torque_fluctuation
description: >-
  Seed 002, 1st gear bench: rattle index and power loss over the 2nd-order torque fluctuation I_dyno*A, A = 150-1500 rad/s^2.
scenario: ../scenarios/dct_rattle_1st.yaml
mode: grid
ensemble: 10
trend: [gear_5.rattle_index_w, overall_rattle_index_sqrt_w]
duration_s: 1.5
set:
  indices.skip_s: 0.5
  engine.ramp.from_scale: 1.0
  engine.ramp.to_scale: 1.0
parameters:
  - path: engine.harmonics[0].amplitude_nm
    values: [150.0, 300.0, 600.0, 900.0, 1200.0, 1500.0]   # I_dyno * A, I_dyno = 1 kg m^2
