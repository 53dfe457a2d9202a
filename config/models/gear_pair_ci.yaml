# Seed 003 (Liu et al. 2018): one spur pair with backlash plus an engaging clearance at the input
# shaft (CI, eq. 1): synchronizer / sleeve between the driver and gear 1.
# Gear data as gear_pair_nc.yaml (Table 1, readings in transmission_sim/studies/gear_pair_table.py).
# Engaging clearance (torsional_backlash, exact contact), on r_D = r_1 = 0.0704769 m:
#   stiffness k_1 * r_1^2 = 5e10 N/m * r_1^2 = 2.4835e8 N m/rad (text: k_1 = k_2 = 5e10 N/m)
#   half clearance b_1 = b / r_1 = 200 um / r_1 = 2.8378e-3 rad (0.163 deg; 2b_1 is not given in 003)
#   damping eq. 5 on I_D, I_1, zeta 0.08: 2*0.08*sqrt(5e10/(r^2/I_D + r^2/I_1)) * r^2 = 158.22 N m s/rad
# The drive torque T_D is the scenario's engine mean torque on `driver`; T_L = T_D keeps the speed.
name: gear_pair_ci
description: >-
  Seed 003 gear pair, CI configuration (eq. 1): driver, gear 1 and gear 2 + load; engaging
  clearance between driver and gear 1, spur mesh with backlash and eq. 4 stiffness, load torque.
source: "seed 003, eq. 1, 4-6, Table 1 (backlash unit read as um; b_1 = b chosen)"
bodies:
  - {name: driver, inertia_kg_m2: 0.007875}   # I_D = I_1
  - {name: input, inertia_kg_m2: 0.007875}    # I_1 (gear 1)
  - {name: output, inertia_kg_m2: 0.01575}    # I_2 + I_L = 7.875e-3 * (1 + i_L), i_L = 1
couplings:
  - {type: torsional_backlash, name: clearance, body_a: driver, body_b: input,   # 003 eq. 1, k_1 f_b1
     stiffness_nm_rad: 2.4834999981360626e+08, damping_nms_rad: 158.2203526137251,
     half_clearance_rad: 2.837807393269099e-03, contact: exact, damping: always}   # 003 eq. 1-3: c_1 outside f_b1
  - {type: gear_mesh, name: mesh, body_a: input, body_b: output,   # 003 eq. 1, 4-6
     base_radius_a_m: 0.07047694655894313, base_radius_b_m: 0.07047694655894313, teeth_a: 50, teeth_b: 50,
     stiffness_n_m: 4.2e+08, damping_ns_m: 2919.4956427589095, half_backlash_m: 2.0e-04,
     contact: exact, damping: always,   # 003 eq. 1-3: c (r1 dtheta1 - r2 dtheta2) outside f_b
     stiffness_harmonics: [   # 003 eq. 4, k_tp = k_0/1.77, phi_r = atan2(1-cos(2 pi r 0.77), sin(2 pi r 0.77))
       {order: 1, amplitude_n_m: 9.989930e+07, phase_rad: 2.419026},
       {order: 2, amplitude_n_m: 7.493557e+07, phase_rad: 1.696460},
       {order: 3, amplitude_n_m: 4.164690e+07, phase_rad: 0.973894},
       {order: 4, amplitude_n_m: 9.391918e+06, phase_rad: 0.251327},
       {order: 5, amplitude_n_m: 1.371617e+07, phase_rad: 2.670354}]}
  - {type: load_torque, name: load_torque, body: output, torque_nm: 100.0}   # T_L = T_D (eq. 1)
