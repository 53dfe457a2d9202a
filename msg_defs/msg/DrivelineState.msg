# Driveline state at the end of one exchange step plus the high-rate mesh samples taken inside it:
# batched sample i (i = 0 .. samples_per_step-1) is at stamp - (samples_per_step - i) * sample_period_s.
# Batched arrays are row-major [sample][mesh]: element (i, j) is at index i * len(mesh_names) + j.
std_msgs/Header header        # stamp = sim time at the END of step `step` (= time_s), the time of the scalar values below
uint64 step                   # exchange step index k (-)
float64 time_s                # sim time at the end of the step (s)
string[] body_names           # bodies (inertias), model order
float64[] angle_rad           # body angle at the end of the step (rad)
float64[] speed_rad_s         # body speed at the end of the step (rad/s)
string[] coupling_names       # couplings (shafts, clutch dampers, meshes, drags), model order
float64[] coupling_torque_nm  # torque transmitted from the coupling's first body (minus the torque on it) at the end of the step (N m)
float64[] coupling_loss_power_w  # power dissipated in the coupling at the end of the step (W)
string[] mesh_names           # gear meshes, model order
float64[] mesh_half_backlash_m     # half backlash x_b per mesh (m)
float64[] mesh_output_base_radius_m  # base radius of the driven gear per mesh (m)
float64 sample_period_s       # period of the batched samples below (s)
uint32 samples_per_step       # number of batched samples per mesh in this message (-)
float64[] mesh_displacement_m       # relative displacement along the line of action delta (m)
float64[] mesh_velocity_m_s         # relative velocity along the line of action (m/s)
float64[] mesh_acceleration_m_s2    # relative acceleration along the line of action (m/s^2)
float64[] mesh_force_n              # mesh force along the line of action, elastic + damping (N)
