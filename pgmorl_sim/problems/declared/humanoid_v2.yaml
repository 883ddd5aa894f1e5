# MO-Humanoid-v2 declared (docs/PROBLEM_YAML.md); steps bit for bit like the C++ class (docs/PROBLEMS.md).
name: MO-Humanoid-v2-declared
description: Humanoid with whole-body forward speed and energy efficiency.
model: ../../models/humanoid.xml
timestep: 0.003
frame_skip: 5
horizon: 1000
observation:                             # 22 + 23 + 140 + 84 + 23 + 84 = 376
  - {field: qpos, from: 2}
  - {field: qvel}
  - {field: cinert}
  - {field: cvel}
  - {field: qfrc_actuator}
  - {field: cfrc_ext}                    # stays 0: mj_step does not compute it
action:
  low: ctrlrange                         # +-0.4, applied by MuJoCo only
  high: ctrlrange
  clip: false
objectives:
  - name: Forward Speed                  # 1.25 (x1 - x0) / dt + 3, rounded as written
    terms:
      - {term: displacement, com: x, weight: 1.25, divide_by_dt: true}
      - {term: constant, value: 3.0}
  - name: Energy Efficiency              # 3 - 4 |u|^2 + 3, u = action clamped to the ctrlrange
    terms:
      - {term: constant, value: 3.0}
      - {term: control_cost, clamp_to_ctrlrange: true, weight: -4.0, fma: true}
      - {term: constant, value: 3.0}
termination:
  healthy:
    - {qpos: 2, min: 1.0, max: 2.0, inclusive: true}   # torso height (free joint z)
reset_noise: {qpos: 0.01, qvel: 0.01}
