# One unit of META's rollout work (pgmorl_learner::MetaTaskSpec), sent in a Task goal with
# mode MODE_META_TRAIN or MODE_META_ADAPT. The goal's policy is the meta-policy (actor and
# obs_stats are used) and its weight the task's preference.
uint32 iteration          # meta-iteration (1-based) of a train task; 0 for adaptation [-]
uint32 index              # task in the meta-batch, or the adapted preference's id [-]
uint32 fast_batch         # envs per batch [-]
uint32 rollout_steps      # steps per env per batch [steps]
uint32 steps              # inner gradient steps [-]
float64 fast_lr           # inner step size [-]
float64 gamma             # discount [-]
float64 gae_lambda        # GAE lambda [-]
uint64[] noise_seeds      # action-noise seed of each batch (steps + 1 for train, steps for adapt)
uint64[] env_seeds        # env seed of each batch's fresh session, likewise
uint32 eval_episodes      # adapt: deterministic evaluation episodes [-]
uint64 eval_seed          # adapt: evaluation seed
