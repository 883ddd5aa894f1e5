# MO-HalfCheetah-v2 declared (docs/PROBLEM_YAML.md); steps bit for bit like the C++ class (docs/PROBLEMS.md).
name: MO-HalfCheetah-v2-declared
description: HalfCheetah with forward speed (capped at 4 m/s) and energy efficiency.
model: ../../models/half_cheetah.xml
timestep: 0.01
frame_skip: 5
horizon: 500
observation:
  - {field: qpos, from: 1}
  - {field: qvel}
action:
  low: -1
  high: 1
objectives:
  - name: Forward Speed                  # min(4, v) + 1
    terms:
      - {term: velocity, joint: rootx, clip: [null, 4.0]}
      - {term: constant, value: 1.0}
  - name: Energy Efficiency              # 4 - |a|^2 + 1
    terms:
      - {term: constant, value: 4.0}
      - {term: control_cost, weight: -1.0}
      - {term: constant, value: 1.0}
termination:
  healthy:
    - {joint: rooty, abs: true, max: {deg: 50}}   # torso pitch
