# A rollout of E environments for T steps, time-major: index (t * E + e).
uint32 num_envs            # E [-]
uint32 steps_per_env       # T [-]
uint32 obs_dim
uint32 act_dim
uint32 obj_dim
float32[] observations     # normalised observations fed to the policy, T*E*obs_dim [-]
float32[] actions          # sampled (unclipped) actions, T*E*act_dim [action units]
float32[] log_probs        # log-probability of each action under the policy, T*E [nats]
float64[] rewards          # raw objective reward vectors, T*E*obj_dim [objective units]
uint8[] terminated         # 1 where the step ended the episode by the termination rule, T*E
uint8[] truncated          # 1 where the step hit the time limit (may also be terminated), T*E
uint8[] unstable           # 1 where the physics went non-finite and the env was reset, T*E
float32[] final_observations  # normalised observations after the last step, E*obs_dim [-]
float64[] episode_objectives  # objective sums of episodes completed in this rollout, K*obj_dim [objective units]
uint32[] episode_lengths      # lengths of those K episodes [steps]
RunningStats obs_stats     # observation statistics after the rollout's updates
