# MO-Hopper-v3: PGMORL settings (supplement Tables 2-3, implementation_facts.md §3-§4, §9).
problem: MO-Hopper-v3
profile_paper:               # the paper's budget
  env_steps_per_task: 8000000     # environment steps per task over the whole run (Table 2 env_steps)
  warmup_iterations: 200      # m_w
  update_iterations: 40      # m_t
profile_quick:               # short run for this 2-core machine (not the paper's budget): 100 iterations of 512 x 4 env steps
  env_steps_per_task: 204800
  warmup_iterations: 40
  update_iterations: 10
  steps_per_env: 512          # rollout length per env per iteration (paper: ppo/num_steps)
evolution:
  num_tasks: 15              # n tasks per generation
  delta_weight: 0.25           # warm-up simplex grid step
  min_weight: 0.0
  max_weight: 1.0
  pbuffer_num: 20            # P_num of the code: simplex step 1/(P_num-1) -> 210 directions (Table 2 lists 210)
  pbuffer_size: 2            # P_size
  num_weight_candidates: 7   # K
  sparsity_weight: 1.0e+6       # (signed exponent: YAML 1.1 reads 1.0e6 as a string) alpha in HV - alpha*S (paper's notation: -alpha)
ppo:
  num_steps: 2048            # steps per env per iteration
  num_envs: 4            # env copies per task
  lr: 3.0e-4
  lr_decay: true
  gamma: 0.995
  gae_lambda: 0.95
  num_mini_batch: 32
  ppo_epoch: 10
  clip_param: 0.2
  entropy_coef: 0.0
  value_loss_coef: 0.5
  max_grad_norm: 0.5
  adam_eps: 1.0e-5
eval_episodes: 1         # deterministic evaluation episodes per snapshot
