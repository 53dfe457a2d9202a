# Seed 004 model, drag x backlash map (the shape of seed 002 Figures 18-21, which map the rattle
# index and power loss over viscosity / drag against backlash, here on the manual transmission
# that exists): c_4 (T_D4, unloaded overdrive gear vs output shaft) at 100, 150, 200, 220, 500, 1000 %
# of baseline, with the engine mean torque re-balanced (linked, as in seed004_td4_drag.yaml),
# against the half backlash x_b of the unloaded gear pair from 10 um to 200 um (log spaced; the
# seed 004 value is 50 um). The c_4 values include the Table 5 rows 150 / 200 / 220 %.
# 6 x 6 = 36 points of 1.5 s (indices after 1 s): well under a minute on 2 cores.
#   transmission-sim sweep --study config/studies/seed004_drag_x_backlash.yaml --out /tmp/drag_xb
# ensemble: 5 perturbed members per point (engine mean torque x (1 + k 1e-9), docs/reports_and_sweeps.md):
# rattle is chaotic, so each point reports a mean and a 95 % interval, and a trend is read only
# where the intervals of neighbouring points separate; 5 members keep the grid affordable.
name: seed004_drag_x_backlash
description: >-
  Seed 004, 3rd engaged, OD unloaded, 950 rpm: rattle index and power loss over the T_D4 drag
  coefficient c_4 and the half backlash of the unloaded overdrive gear pair.
scenario: ../scenarios/mt_rattle_3rd_overdrive.yaml
mode: grid
ensemble: 5
duration_s: 1.5
set:
  indices.skip_s: 1.0
parameters:
  - path: model.couplings.drag_unloaded.coefficient_nms_rad
    values: [0.0112188, 0.0168282, 0.0224376, 0.02468136, 0.056094, 0.112188]
    linked:
      engine.mean_torque_nm: [5.39211, 5.59162, 5.79113, 5.87093, 6.98818, 8.98326]
  - path: model.couplings.gear_unloaded.half_backlash_m
    values: "log:1e-5:2e-4:6"
