# A policy snapshot taken after one MOPG iteration of a task.
uint32 iteration           # iteration within the task, 1-based [-]
uint32 global_iteration    # global iteration index j used for the learning-rate schedule [-]
float64[] objectives       # evaluated objective vector (deterministic policy, raw, undiscounted) [objective units]
float64[] episode_lengths  # length of each evaluation episode [steps]
PolicyState policy         # full state; arrays empty if this snapshot's state was not requested
