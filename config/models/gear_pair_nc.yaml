# Seed 003 (Liu et al. 2018): one spur pair with backlash, no engaging clearance (NC, eq. 3).
# Table 1 data; readings and derivations in transmission_sim/studies/gear_pair_table.py:
#   50/50 teeth, module 3 mm, 20 deg: base radius r = 0.075*cos(20 deg) = 0.0704769 m
#   gear inertia I = 2.8 kg * 0.075^2 / 2 = 7.875e-3 kg m^2 (solid disc, pitch radius; 2.77 kg steel)
#   driver I_D = I_1, load I_L = i_L * I_D with load inertia ratio i_L = 1 (default)
#   backlash: Table 1 prints "b 200 mm", read as b = 200 um (half backlash; unit misprint)
#   mesh stiffness k_0 = 420e6 N/m, ICR 1.77: eq. 4 harmonics r = 1..5 over the mesh phase 50*theta_input
#   mesh damping eq. 5 with the gear inertias: c = 2*0.08*sqrt(k_0/(r^2/I_1 + r^2/I_2)) = 2919.50 N s/m
#   linear mesh frequency (k_0, these bodies): sqrt(k_0*(r^2/I_in + r^2/I_out))/(2 pi) = 2590.4 Hz
# The drive torque T_D is the scenario's engine mean torque on `input`; the load torque T_L here
# must balance it (T_L = T_D * r_2/r_1 = T_D) so that the mean speed (mesh frequency) is kept.
name: gear_pair_nc
description: >-
  Seed 003 gear pair, NC configuration (eq. 3): driver + gear 1 and gear 2 + load as two bodies,
  one 50/50 spur mesh with backlash and time-varying stiffness (eq. 4-6), constant load torque.
source: "seed 003, eq. 3-6, Table 1 (backlash unit read as um)"
bodies:
  - {name: input, inertia_kg_m2: 0.01575}    # I_D + I_1 = 2 * 7.875e-3
  - {name: output, inertia_kg_m2: 0.01575}   # I_2 + I_L = 7.875e-3 * (1 + i_L), i_L = 1
couplings:
  - {type: gear_mesh, name: mesh, body_a: input, body_b: output,   # 003 eq. 3-6
     base_radius_a_m: 0.07047694655894313, base_radius_b_m: 0.07047694655894313, teeth_a: 50, teeth_b: 50,
     stiffness_n_m: 4.2e+08, damping_ns_m: 2919.4956427589095, half_backlash_m: 2.0e-04,
     contact: exact, damping: always,   # 003 eq. 1-3: c (r1 dtheta1 - r2 dtheta2) outside f_b
     stiffness_harmonics: [   # 003 eq. 4, k_tp = k_0/1.77, phi_r = atan2(1-cos(2 pi r 0.77), sin(2 pi r 0.77))
       {order: 1, amplitude_n_m: 9.989930e+07, phase_rad: 2.419026},
       {order: 2, amplitude_n_m: 7.493557e+07, phase_rad: 1.696460},
       {order: 3, amplitude_n_m: 4.164690e+07, phase_rad: 0.973894},
       {order: 4, amplitude_n_m: 9.391918e+06, phase_rad: 0.251327},
       {order: 5, amplitude_n_m: 1.371617e+07, phase_rad: 2.670354}]}
  - {type: load_torque, name: load_torque, body: output, torque_nm: 100.0}   # T_L = T_D (eq. 3)
