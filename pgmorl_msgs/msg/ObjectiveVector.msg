# One evaluated policy: its objective vector, the weight that produced it and its id.
uint64 policy_id          # unique id of the policy snapshot within a run [-]
float64[] objectives      # F(pi): undiscounted episode sums of the raw objectives, length m [objective units]
float64[] weight          # scalarisation weight of the task that produced it, sums to 1, length m [-]
uint32 generation         # generation in which it was produced (0 = warm-up) [-]
