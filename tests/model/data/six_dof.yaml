# Test-only 6-DOF driveline in the layout of seed 004 Fig. 1 (values are plausible, not the paper's).
name: six_dof_test
description: flywheel - clutch damper - hub - shaft - input - headset - counter - engaged / unloaded gears
source: "tests only; layout of seed 004 Fig. 1"
bodies:
  - {name: flywheel, inertia_kg_m2: 0.2}
  - {name: hub, inertia_kg_m2: 0.003}
  - {name: input, inertia_kg_m2: 0.004}
  - {name: counter, inertia_kg_m2: 0.008}
  - {name: output, inertia_kg_m2: 0.02}
  - {name: unloaded_od, inertia_kg_m2: 2.0e-4}
couplings:
  - {type: clutch_damper, name: clutch, body_a: flywheel, body_b: hub,
     stage1_stiffness_nm_rad: 500.0, stage2_stiffness_nm_rad: 5000.0, transition_angle_rad: 0.14,
     hysteresis1_nm: 2.0, hysteresis2_nm: 10.0, sigma: 1.0e6, sigma_velocity_s_rad: 20.0}
  - {type: shaft, name: input_shaft, body_a: hub, body_b: input, stiffness_nm_rad: 5000.0, damping_nms_rad: 0.05}
  - {type: gear_mesh, name: headset, body_a: input, body_b: counter,
     base_radius_a_m: 0.03, base_radius_b_m: 0.045, teeth_a: 20, teeth_b: 30,
     stiffness_n_m: 1.0e8, damping_ratio: 0.05, half_backlash_m: 5.0e-5, sigma_1_m: 1.0e8}
  - {type: gear_mesh, name: engaged, body_a: counter, body_b: output,
     base_radius_a_m: 0.04, base_radius_b_m: 0.04, stiffness_n_m: 1.0e8, damping_ratio: 0.05,
     half_backlash_m: 5.0e-5}
  - {type: gear_mesh, name: unloaded, body_a: counter, body_b: unloaded_od,
     base_radius_a_m: 0.05, base_radius_b_m: 0.03, stiffness_n_m: 1.0e8, damping_ratio: 0.05,
     half_backlash_m: 5.0e-5}
  - {type: drag, name: drag_input, body: input, coefficient_nms_rad: 0.002}
  - {type: drag, name: drag_counter, body: counter, coefficient_nms_rad: 0.03}
  - {type: drag, name: drag_output, body: output, coefficient_nms_rad: 0.01}
  - {type: relative_drag, name: drag_od, body_a: unloaded_od, body_b: output, coefficient_nms_rad: 0.003}
