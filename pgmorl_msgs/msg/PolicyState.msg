# Complete, self-contained state of one MOPG policy: everything a task inherits.
# The flat layouts of the parameter arrays are defined by pgmorl::PolicyState (include/pgmorl/policy_state.h).
uint32 obs_dim            # observation size [-]
uint32 act_dim            # action size [-]
uint32 obj_dim            # number of objectives m (critic outputs) [-]
uint32 hidden_dim         # width of each of the two tanh hidden layers (64) [-]
float32[] actor_params    # actor: W1,b1,W2,b2,W_mean,b_mean,log_std, flattened [-]
float32[] critic_params   # vector critic: W1,b1,W2,b2,W_value,b_value, flattened [-]
float32[] adam_m          # Adam first moments, actor then critic, same layout as the params [-]
float32[] adam_v          # Adam second moments, same layout [-]
uint64 adam_step          # number of Adam steps taken so far [-]
float64 learning_rate     # learning rate of the last update [-]
RunningStats obs_stats    # observation normaliser (obs_dim entries) [observation units]
RunningStats obj_stats    # per-objective discounted-return normaliser (obj_dim entries; only var is used) [objective units]
