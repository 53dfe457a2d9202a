# Map of a TCU recording in the form of seed 000 (DCT clunk paper: engine torque, the transmissible
# torque of both clutches, the gearshift-actuator (fork) piston positions, the brake master-cylinder
# pressure; here also the gas pedal position) onto transmission_sim_msgs/TcuCommand.
#   transmission-sim tcu-import config/tcu_maps/seed000_dct_upshift.csv \
#       --map config/tcu_maps/seed000_dct_upshift.yaml --out /tmp/upshift_tcu
# then replay it with a scenario's  tcu: {kind: bag, path: /tmp/upshift_tcu}
# value = raw * unit * scale + offset (offset in SI); delay_s shifts a signal later in time.
time: {column: time_ms, unit: ms}      # origin: first_row (default) -> t = 0 at the first row
step_s: 1.0e-3                         # one /tcu/command per 1 ms exchange step (--step overrides)
resample: linear                       # linear (default) | zoh; per field with resample:
ignore_columns: [gear_actual]          # recorded but not a TCU command
fields:
  engine_torque_request_nm: {column: eng_trq_Nm, unit: N m}
  # seed 000 applied a constant 0.2 s delay to the engine torque on replay; as an import option:
  # engine_torque_request_nm: {column: eng_trq_Nm, unit: N m, delay_s: 0.2}
  throttle: {column: gpp_pct, unit: "%"}
  brake_pressure_pa: {column: brake_bar, unit: bar}
  clutch_capacity_nm:                  # names as in the DCT model file (odd clutch K1, even clutch K2)
    K1: {column: k1_trq_Nm, unit: N m, offset: 2.0}   # seed 000: +2 N m to tune the kiss point
    K2: {column: k2_trq_Nm, unit: N m, offset: 2.0}
  sleeve_position_m:                   # fork / sleeve names as in the DCT model file
    fork_13: {column: fork_13_mm, unit: mm}
    fork_24: {column: fork_24_mm, unit: mm}
