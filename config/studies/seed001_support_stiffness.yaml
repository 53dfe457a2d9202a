# Seed 001 Figure 15 ("support stiffness"): the G8 wheel's support along the G5/G8 line of action,
# from the scenario's 6.7e7 N/m (chosen: static transmission error 7x the rigid one, 1 + k_m/k_s)
# up to 1e10 N/m (practically rigid), in steady D2 before the shift (0.3-0.6 s). The indices table
# gives per mesh the dynamic transmission error (`dte_mean_m`, `dte_rms_m`, `dte_ptp_m`: the
# deflection of G5_G8 plus the support displacement, analysis/odte.py). 001 prints no support
# values (its Table 3 lost its body): the direction and the proportion are what compares.
#   tools/ros_env.sh transmission-sim sweep --study config/studies/seed001_support_stiffness.yaml --out /tmp/seed001_support
name: seed001_support_stiffness
description: >-
  Seed 001 Figure 15: G8 support stiffness 6.7e7 / 2e8 / 1e9 / 1e10 N/m in steady D2, dynamic
  transmission error of G5/G8.
scenario: ../scenarios/at8_d2_to_d3_dte.yaml
mode: grid
duration_s: 0.6
metrics: [indices]
parameters:
  - path: model.couplings.G5_G8_support.stiffness_n_m
    values: [6.7e+07, 2.0e+08, 1.0e+09, 1.0e+10]
