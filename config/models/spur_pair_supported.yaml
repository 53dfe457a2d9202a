# Seed 001 DTE checks: one spur pair with a contact-ratio stiffness, tip relief and the wheel on a
# compliant support (the two mechanisms of 001 Figures 14-15 on their own, without the 8AT).
# Pinion 20 teeth, wheel 30, base radii 0.04 / 0.06 m; k_m = 4e8 N/m, eps = 1.6; tip relief
# C_a = 10 um over 0.3 base pitches; wheel centre on 5e7 N/m. By hand (tests/model/test_mesh_support.py):
#   mesh force F = T / r_a = 100 / 0.04 = 2500 N
#   static transmission error, mean stiffness: F / k_m = 6.25 um rigid, F (1/k_m + 1/k_s) = 56.25 um here
#   mean no-load transmission error of the relief: 0.15 C_a = 1.5 um (the DTE band moves by it)
name: spur_pair_supported
description: >-
  One spur pair (20/30 teeth) with contact-ratio mesh stiffness (eps 1.6), tip relief 10 um and the
  wheel centre on a 5e7 N/m support along the line of action; constant load torque.
source: "seed 001 Figures 14-15 (mechanisms); values chosen, docs/seed_001_fit.md"
bodies:
  - {name: pinion, inertia_kg_m2: 0.01}
  - {name: wheel, inertia_kg_m2: 0.02}
  - {name: wheel_centre, mass_kg: 2.0}          # translational: the wheel's centre along the line of action
couplings:
  - {type: gear_mesh, name: mesh, body_a: pinion, body_b: wheel, teeth_a: 20, teeth_b: 30,
     base_radius_a_m: 0.04, base_radius_b_m: 0.06, stiffness_n_m: 4.0e+08, damping_ratio: 0.1,
     half_backlash_m: 0.0, contact: exact, support_body: wheel_centre,
     profile: {contact_ratio: 1.6, tip_relief_m: 1.0e-05, tip_relief_length: 0.3, terms: 24}}
  - {type: mesh_support, name: wheel_support, mesh: mesh, body: wheel_centre, stiffness_n_m: 5.0e+07,
     damping_ratio: 0.2}
  - {type: load_torque, name: load, body: wheel, torque_nm: 150.0}   # T r_b / r_a: no mean acceleration
