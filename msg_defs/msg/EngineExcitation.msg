# Engine excitation for one exchange step, in the crank-angle (order) domain.
# The integrator evaluates, at every substep and against its own crank angle theta_c (rad),
#   T_E = mean_torque_nm + sum_j amplitude_nm[j] * sin(order[j] * theta_c + phase_rad[j])   (seed 004 eq. 21)
# so firing harmonics above the exchange rate survive the exchange.
std_msgs/Header header        # stamp = sim time at the start of step `step`
uint64 step                   # exchange step index k (-)
float64 mean_torque_nm        # mean engine torque T_m (N m)
float64[] order               # harmonic order per crank revolution (-), e.g. 3, 6, 9 for a V6 four-stroke
float64[] amplitude_nm        # harmonic amplitude T_pj (N m)
float64[] phase_rad           # harmonic phase phi_j (rad)
