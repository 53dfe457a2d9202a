# Seed 002 (Section 3.3, Figure 18 along viscosity) on the 1st-gear bench model, 5th gear pair as in the paper.
# Constant excitation instead of the 90 s ramp: engine.ramp held at scale 0.1 (A = 150 rad/s^2 at
# the dyno), 1.5 s runs, indices after 0.5 s (the idle meshes settle
# within ~0.2 s of the undeflected start; 1 s = 50 cycles analysed, +-10 % chaotic scatter). 6 points.
#   tools/ros_env.sh transmission-sim sweep --study config/studies/seed002_viscosity.yaml --out /tmp/seed002_viscosity
# ensemble: 10 perturbed members per point (engine mean torque x (1 + k 1e-9), docs/reports_and_sweeps.md):
# rattle is chaotic, so each point reports a mean and a 95 % interval, and a trend is read only
# where the intervals of neighbouring points separate (the runner prints a trend line per pair).
name: seed002_viscosity
description: >-
  Seed 002, 1st gear bench, A = 150 rad/s^2: rattle index and power loss of the 5th pair over the oil dynamic viscosity (oil film + idle drags), 5-80 mPa s.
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
  - path: model.couplings.gear_5.oil_film.dynamic_viscosity_pa_s
    values: [0.005, 0.00871, 0.01516, 0.02639, 0.04595, 0.08]
    linked:   # the same oil in the 5th idle wheel's drags (002 eq. 10-14)
      model.couplings.drag_5.dynamic_viscosity_pa_s: [0.005, 0.00871, 0.01516, 0.02639, 0.04595, 0.08]
      model.couplings.drag_5_churning.dynamic_viscosity_pa_s: [0.005, 0.00871, 0.01516, 0.02639, 0.04595, 0.08]
