# MO-Walker2d-v2: every setting of a run (the paper's supplement, Tables 2-3, and the reference launchers).
# Keys are the field names of the structs they fill (pgmorl_evolution/config.h); every key is
# required and an unknown one is an error.
problem: MO-Walker2d-v2
profile_paper:               # the paper's budget
  env_steps_per_task: 5000000     # environment steps per task over the whole run (Table 2 env_steps)
  warmup_iterations: 80      # m_w
  update_iterations: 20      # m_t
profile_quick:               # short run for this 2-core machine (not the paper's budget): 60 iterations of 512 x 4 env steps
  env_steps_per_task: 122880
  warmup_iterations: 30
  update_iterations: 10
  steps_per_env: 512          # rollout length per env per iteration (replaces learner/steps_per_env)
evolution:
  num_tasks: 6              # n tasks per generation
  delta_weight: 0.2           # warm-up simplex grid step
  min_weight: 0.0
  max_weight: 1.0
  pbuffer_num: 100            # P_num (m=3: number of simplex directions)
  pbuffer_size: 2            # P_size
  num_weight_candidates: 7   # K
  sparsity_alpha: 1.0        # alpha in HV - alpha*S (paper's notation: -alpha)
  prediction_fit: reference_trf  # the authors' single trust-region-reflective solve (their selection, docs/RESULTS.md "Density"); multistart: lowest cost of several starts
learner:                     # pgmorl_learner::MopgConfig, sent to the learners with every task
  steps_per_env: 2048        # rollout length per env per iteration [steps]
  num_envs: 4                # env copies per task
  lr: 3.0e-4                 # initial Adam learning rate
  lr_decay_ratio: 1.0        # linear decay to 0 over the run's T_total iterations (0: constant)
  adam_beta1: 0.9
  adam_beta2: 0.999
  adam_eps: 1.0e-5
  gamma: 0.995               # discount (also of the per-objective reward scaling)
  gae_lambda: 0.95
  clip_coef: 0.2             # PPO ratio clip and value clip
  value_loss_coef: 0.5
  entropy_coef: 0.0
  max_grad_norm: 0.5
  reward_clip: 10.0          # clip of the scaled objective rewards
  epochs: 10                 # PPO epochs per iteration
  minibatches: 32            # minibatches per epoch
  eval_episodes: 1           # deterministic evaluation episodes per snapshot (and per warm-up root)
pgmorl_plus:                 # algorithm:=pgmorl_plus only (docs/BEYOND.md); the other algorithms ignore this section
  learner:                   # settings that replace learner/'s, the rest is learner/'s
    gae_lambda: 0.99         # advantages over a longer horizon: +5.7 % HV over six seeds, five up (docs/RESULTS.md)
