# Housing acceleration sampled at a high rate inside one exchange step.
# acceleration_m_s2 is row-major [sample][channel].
std_msgs/Header header        # stamp = sim time at the start of step `step`
uint64 step                   # exchange step index k (-)
float64 sample_period_s       # period of the batched samples (s)
uint32 samples_per_step       # number of samples per channel in this message (-)
string[] channel_names        # measurement point and direction, e.g. "p1_x"
float64[] acceleration_m_s2   # housing acceleration (m/s^2)
string frf_set                # name of the FRF set used; names starting with "synthetic" are not measured
