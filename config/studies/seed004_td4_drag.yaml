# Seed 004 T_D4 study: viscous drag c_4 of the unloaded overdrive gear (relative to the output
# shaft, 004 eq. 23) from 100 % to 1000 % of the baseline 0.0112188 N m s/rad, as 004 Table 5
# (rows 100 / 150 / 200 / 220 / 1000 %) plus the steps in between.
# The engine mean torque moves with c_4 (linked) so that it still balances the drags at 950 rpm,
# exactly as the shipped variants mt_rattle_td4_*.yaml do (T_m = 5.39211 N m + 0.399017 N m per
# +100 % of c_4; config/scenarios/mt_rattle_td4_1000.yaml: 8.98326 N m). Without it the driveline
# would accelerate or slow down during the run.
# Short runs (1.5 s, indices after the 1 s clutch-mode transient): 12 points, about half a minute on
# 2 cores. For Table 5 numbers use the scenarios' own 3 s runs.
#   transmission-sim sweep --study config/studies/seed004_td4_drag.yaml --out /tmp/td4
# percent of baseline: 100, 150, 200, 220, 300, 400, 500, 600, 700, 800, 900, 1000
# ensemble: 10 perturbed members per point (engine mean torque x (1 + k 1e-9), docs/reports_and_sweeps.md):
# rattle is chaotic, so each point reports a mean and a 95 % interval, and a trend is read only
# where the intervals of neighbouring points separate (the runner prints a trend line per pair).
name: seed004_td4_drag
description: >-
  Seed 004, 3rd engaged, OD unloaded, 950 rpm: rattle index, impacts, relative acceleration and
  power loss per mesh against the T_D4 drag coefficient c_4 (100-1000 % of baseline).
scenario: ../scenarios/mt_rattle_3rd_overdrive.yaml
mode: grid
ensemble: 10
trend: [gear_unloaded.rattle_index_w, overall_rattle_index_sqrt_w]
duration_s: 1.5
set:
  indices.skip_s: 1.0
parameters:
  - path: model.couplings.drag_unloaded.coefficient_nms_rad
    values: [0.0112188, 0.0168282, 0.0224376, 0.02468136, 0.0336564, 0.0448752, 0.056094, 0.0673128, 0.0785316, 0.0897504, 0.1009692, 0.112188]
    linked:
      engine.mean_torque_nm: [5.39211, 5.59162, 5.79113, 5.87093, 6.19014, 6.58916, 6.98818, 7.38719, 7.78621, 8.18523, 8.58424, 8.98326]
