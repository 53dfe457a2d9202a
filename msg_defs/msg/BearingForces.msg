# Bearing reaction forces sampled at a high rate inside one exchange step.
# force_n is row-major [sample][bearing][axis], axis = x, y, z of the housing frame.
std_msgs/Header header        # stamp = sim time at the start of step `step`
uint64 step                   # exchange step index k (-)
float64 sample_period_s       # period of the batched samples (s)
uint32 samples_per_step       # number of samples per bearing in this message (-)
string[] bearing_names        # bearings, model order
float64[] force_n             # force on the housing at each bearing (N)
