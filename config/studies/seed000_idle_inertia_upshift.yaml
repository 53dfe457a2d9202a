# Seed 000 case study ("Effects of the idle gear inertia", Figure 21): the 2nd idle gear's inertia
# -7, -3.5, 0, +3.5, +7 % of its normal-production value (0.0015 kg m^2, config/models/dct_7speed.yaml)
# on the upshift manoeuvre; clunk indices (peak-to-peak and RMS of the housing acceleration) per shift-event
# window. The grouped bar chart plots/clunk_peak_to_peak_p1_mag.png compares the peak-to-peak per gear
# engagement and cross-shift for the five variants (000 Figure 21); results.csv holds every window
# and channel. The housing FRFs are SYNTHETIC (config/frf/synthetic_dct_housing.yaml), so only the
# comparison between variants means something, as in 000 ("valid for comparative analysis").
#   tools/ros_env.sh transmission-sim sweep --study config/studies/seed000_idle_inertia_upshift.yaml --out /tmp/seed000_upshift
name: seed000_idle_inertia_upshift
description: >-
  Seed 000 Figure 21: 2nd idle gear inertia -7 / -3.5 / 0 / +3.5 / +7 % on the GPP 20 % upshift,
  clunk indices per shift event.
scenario: ../scenarios/dct_upshift_1_to_4.yaml
mode: grid
metrics: [clunk, sound]
sound_transfer: ../sound/synthetic_sound_p1.csv
parameters:
  - path: model.bodies.gear2.inertia_kg_m2
    values: [0.001395, 0.0014475, 0.0015, 0.0015525, 0.001605]
