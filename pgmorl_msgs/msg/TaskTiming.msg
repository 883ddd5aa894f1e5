# Where a learner's wall time on one task went (learner-side clocks; the simulator's shares as its
# replies state them). What the learner waited for beyond the simulator's own time is transport:
# rollout_seconds - sim_rollout_seconds, eval_seconds - sim_eval_seconds.
float64 wall_seconds         # goal taken up to result built [s]
float64 setup_seconds        # simulator client and learner construction [s]
float64 rollout_seconds      # rollout calls as the learner waited for them [s]
float64 sim_rollout_seconds  # the simulator's time on them [s]
float64 physics_seconds      # of it: env stepping [s]
float64 policy_seconds       # of it: actor forward, sampling, normalisation [s]
float64 update_seconds       # PPO update (reward scaling, GAE, epochs) [s]
float64 eval_seconds         # evaluation calls as the learner waited for them [s]
float64 sim_eval_seconds     # the simulator's time on them [s]
float64 feedback_seconds     # feedback and snapshots: policy states to messages, publishing [s]
uint64 eval_steps            # env steps of the evaluation episodes [steps]
uint32 wide_rollouts         # rollouts the simulator stepped on more than one thread [-]
