# Seed 002 (Section 3.3, Figure 19 along drag torque) on the 1st-gear bench model, 5th gear pair as in the paper.
# Constant excitation instead of the 90 s ramp: engine.ramp held at scale 0.1 (A = 150 rad/s^2 at
# the dyno), 1.5 s runs, indices after 0.5 s (the idle meshes settle
# within ~0.2 s of the undeflected start; 1 s = 50 cycles analysed, +-10 % chaotic scatter). 6 points.
# The range spans the rattle threshold: the drag holds the wheel on its drive flank once
# T_d > I_5 * alpha_wheel (0.2 N m at A = 150: scale ~3.0; shipped drag 0.067 N m at scale 1).
#   tools/ros_env.sh transmission-sim sweep --study config/studies/seed002_drag.yaml --out /tmp/seed002_drag
# ensemble: 10 perturbed members per point (engine mean torque x (1 + k 1e-9), docs/reports_and_sweeps.md):
# rattle is chaotic, so each point reports a mean and a 95 % interval, and a trend is read only
# where the intervals of neighbouring points separate (the runner prints a trend line per pair).
name: seed002_drag
description: >-
  Seed 002, 1st gear bench, A = 150 rad/s^2: rattle index and power loss over the drag-torque scale of the 5th idle wheel (0.25-8 x, across the threshold T_d = I_5 alpha_wheel at ~3.0 x).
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
  - path: model.couplings.drag_5.scale
    values: [0.25, 0.5, 1.0, 2.0, 4.0, 8.0]   # x2 steps
    linked:
      model.couplings.drag_5_churning.scale: [0.25, 0.5, 1.0, 2.0, 4.0, 8.0]
