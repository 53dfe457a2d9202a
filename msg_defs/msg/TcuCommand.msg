# Transmission control unit command for one exchange step.
std_msgs/Header header        # stamp = sim time at the start of step `step`
uint64 step                   # exchange step index k (-)
float64 engine_torque_request_nm   # engine torque requested by the TCU (N m); NaN when not used
float64 throttle              # pedal / throttle position (-, 0..1)
float64 brake_pressure_pa     # brake line pressure (Pa)
string[] clutch_names         # names of the clutches addressed, as in the model file
float64[] clutch_capacity_nm  # transmissible torque per clutch (N m), same order as clutch_names
string[] sleeve_names         # names of the synchronizer sleeves / forks, as in the model file
float64[] sleeve_position_m   # sleeve / fork position per sleeve (m), same order as sleeve_names
