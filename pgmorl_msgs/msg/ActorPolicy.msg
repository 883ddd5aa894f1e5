# What a simulator needs to act with a policy (pgmorl::ActorPolicy, include/pgmorl/actor_policy.h):
# its network shape, the actor's parameters and the observation normaliser. The rest of a
# PolicyState (critic, Adam moments, objective normaliser) is the learner's alone.
uint32 obs_dim            # observation size [-]
uint32 act_dim            # action size [-]
uint32 obj_dim            # objectives of the problem the policy is for [-]
uint32 hidden_dim         # width of each of the two tanh hidden layers (64) [-]
float32[] actor_params    # actor: W1,b1,W2,b2,W_mean,b_mean,log_std, flattened [-]
RunningStats obs_stats    # observation normaliser (obs_dim entries) [observation units]
