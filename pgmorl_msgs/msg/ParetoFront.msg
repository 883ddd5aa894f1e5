# The external Pareto archive after one generation.
std_msgs/Header header    # stamp = time of publication
uint32 generation         # 0 = after warm-up, then 1, 2, ... [-]
uint32 num_generations    # total generations the run will have [-]
uint64 total_env_steps    # environment steps consumed so far by all tasks [steps]
uint64 budget_env_steps   # environment steps the whole run may consume [steps]
string problem            # e.g. MO-Hopper-v3
string algorithm          # pgmorl | ra | pfa | moead | random
string[] objective_names  # names of the m objectives, in order
ObjectiveVector[] points  # archive members, sorted by objective 1 ascending
float64 hypervolume       # hypervolume of the points w.r.t. reference_point [objective units^m]
float64 sparsity          # sparsity S of the points (implementation_facts §7) [objective units^2]
float64[] reference_point # hypervolume reference point (the origin by default)
