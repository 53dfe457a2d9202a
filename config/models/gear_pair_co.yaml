# Seed 003 (Liu et al. 2018): one spur pair with backlash plus an engaging clearance at the output
# shaft (CO, eq. 2): synchronizer / sleeve between gear 2 and the load.
# Gear data as gear_pair_nc.yaml (Table 1, readings in transmission_sim/studies/gear_pair_table.py).
# Engaging clearance (torsional_backlash, exact contact), on r_L = r_2 = 0.0704769 m:
#   stiffness k_2 * r_2^2 = 2.4835e8 N m/rad, half clearance b_2 = b / r_2 = 2.8378e-3 rad,
#   damping eq. 5 on I_2, I_L, zeta 0.08: 158.22 N m s/rad at i_L = 1
#   (other i_L: gear_pair_sweep.load_inertia_overrides recomputes I_L and this damping)
# The drive torque T_D is the scenario's engine mean torque on `input`; T_L = T_D keeps the speed.
name: gear_pair_co
description: >-
  Seed 003 gear pair, CO configuration (eq. 2): driver + gear 1, gear 2 and load; spur mesh with
  backlash and eq. 4 stiffness, engaging clearance between gear 2 and the load, load torque.
source: "seed 003, eq. 2, 4-6, Table 1 (backlash unit read as um; b_2 = b chosen)"
bodies:
  - {name: input, inertia_kg_m2: 0.01575}     # I_D + I_1 = 2 * 7.875e-3
  - {name: gear2, inertia_kg_m2: 0.007875}    # I_2
  - {name: load, inertia_kg_m2: 0.007875}     # I_L = i_L * I_D, i_L = 1
couplings:
  - {type: gear_mesh, name: mesh, body_a: input, body_b: gear2,   # 003 eq. 2, 4-6
     base_radius_a_m: 0.07047694655894313, base_radius_b_m: 0.07047694655894313, teeth_a: 50, teeth_b: 50,
     stiffness_n_m: 4.2e+08, damping_ns_m: 2919.4956427589095, half_backlash_m: 2.0e-04,
     contact: exact, damping: always,   # 003 eq. 1-3: c (r1 dtheta1 - r2 dtheta2) outside f_b
     stiffness_harmonics: [   # 003 eq. 4, k_tp = k_0/1.77, phi_r = atan2(1-cos(2 pi r 0.77), sin(2 pi r 0.77))
       {order: 1, amplitude_n_m: 9.989930e+07, phase_rad: 2.419026},
       {order: 2, amplitude_n_m: 7.493557e+07, phase_rad: 1.696460},
       {order: 3, amplitude_n_m: 4.164690e+07, phase_rad: 0.973894},
       {order: 4, amplitude_n_m: 9.391918e+06, phase_rad: 0.251327},
       {order: 5, amplitude_n_m: 1.371617e+07, phase_rad: 2.670354}]}
  - {type: torsional_backlash, name: clearance, body_a: gear2, body_b: load,   # 003 eq. 2, k_2 f_b2
     stiffness_nm_rad: 2.4834999981360626e+08, damping_nms_rad: 158.2203526137251,
     half_clearance_rad: 2.837807393269099e-03, contact: exact, damping: always}   # 003 eq. 1-3: c_1 outside f_b1
  - {type: load_torque, name: load_torque, body: load, torque_nm: 100.0}   # T_L = T_D (eq. 2)
