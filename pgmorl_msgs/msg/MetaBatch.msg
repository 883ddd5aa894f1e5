# One batch of a META train task as the outer update needs it (time-major, index t * fast_batch + e).
float32[] observations    # normalised observations the policy saw, n x obs_dim [-]
float32[] actions         # sampled actions, n x act_dim [action units]
float64[] advantages      # normalised GAE advantages of the scalarised reward, n [-]
float64 mean_return       # scalarised reward of the batch per trajectory [reward units]
