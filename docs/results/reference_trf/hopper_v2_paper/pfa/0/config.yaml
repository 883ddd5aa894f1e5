problem: 'MO-Hopper-v2'
profile_paper:
  env_steps_per_task: 8000000
  warmup_iterations: 200
  update_iterations: 40
profile_quick:
  env_steps_per_task: 122880
  warmup_iterations: 30
  update_iterations: 10
  steps_per_env: 512
evolution:
  num_tasks: 6
  delta_weight: 0.20000000000000001
  min_weight: 0.0
  max_weight: 1.0
  pbuffer_num: 100
  pbuffer_size: 2
  num_weight_candidates: 7
  sparsity_alpha: 1.0
  prediction_fit: 'reference_trf'
learner:
  steps_per_env: 2048
  num_envs: 4
  lr: 0.00029999999999999997
  lr_decay_ratio: 1.0
  adam_beta1: 0.90000000000000002
  adam_beta2: 0.999
  adam_eps: 1.0000000000000001e-05
  gamma: 0.995
  gae_lambda: 0.94999999999999996
  clip_coef: 0.20000000000000001
  value_loss_coef: 0.5
  entropy_coef: 0.0
  max_grad_norm: 0.5
  reward_clip: 10.0
  epochs: 10
  minibatches: 32
  eval_episodes: 1
algorithm: 'pfa'
config_file: ''
config_problem: 'hopper_v2'
discover: true
learners: ['/learner_0/task', '/learner_1/task']
output_dir: '/work/runs2/hopper_v2_paper/pfa/0'
overwrite: false
profile: 'paper'
resume: false
resume_other_code: false
seed: 0
wait_subscribers: 1
