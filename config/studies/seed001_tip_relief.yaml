# Seed 001 Figure 14 ("profile modification" of G6/G10, its Table 2 values lost): linear tip relief
# C_a = 0 / 5 / 10 um at both tips over 0.3 base pitches (contact ratio 1.6), in steady D2
# (0.3-0.6 s). The relief is a no-load transmission error e(phi) of mean 0.15 C_a
# (elements/mesh_profile.py): the DTE band of G6_G10 moves by about that mean while its width
# changes little, which is what 001 reports (band from (-2, -4) to (0, 2), amplitude about the same).
#   tools/ros_env.sh transmission-sim sweep --study config/studies/seed001_tip_relief.yaml --out /tmp/seed001_relief
name: seed001_tip_relief
description: >-
  Seed 001 Figure 14: tip relief 0 / 5 / 10 um on G6/G10 in steady D2, dynamic transmission error
  band (mean, RMS, peak-to-peak).
scenario: ../scenarios/at8_d2_to_d3_dte.yaml
mode: grid
duration_s: 0.6
metrics: [indices]
set: {model.couplings.G6_G10.profile.tip_relief_length: 0.3}
parameters:
  - path: model.couplings.G6_G10.profile.tip_relief_m
    values: [0.0, 5.0e-06, 1.0e-05]
