name: test_base
description: test-only scenario on the 6-DOF test model
model: six_dof.yaml
run: {duration_s: 0.05, exchange_step_s: 1.0e-3, substep_s: 1.0e-5, output_rate_hz: 20000, seed: 0,
      lockstep_timeout_s: 10.0}
engine:
  body: flywheel
  mean_torque_nm: 3.0
  harmonics: [{order: 3, amplitude_nm: 30.0, phase_rad: 0.0}, {order: 6, amplitude_nm: 10.0}]
initial: {speed_rpm: 950, static_equilibrium: true}
tcu: {kind: constant, command: {throttle: 0.2}}
housing: {frf: ../frf/none.yaml, output_rate_hz: 20000}
indices: {skip_s: 0.01}
