# MO-Walker2d-v2 declared (docs/PROBLEM_YAML.md); steps bit for bit like the C++ class (docs/PROBLEMS.md).
name: MO-Walker2d-v2-declared
description: Walker2d with forward speed and energy efficiency; Gym's height and pitch rule.
model: ../../models/walker2d.xml
timestep: 0.002
frame_skip: 4
horizon: 500
observation:
  - {field: qpos, from: 1}
  - {field: qvel, clip: [-10, 10]}
action:
  low: -1
  high: 1
objectives:
  - name: Forward Speed                  # v + 1
    terms:
      - {term: velocity, joint: rootx}
      - {term: constant, value: 1.0}
  - name: Energy Efficiency              # 4 - |a|^2 + 1
    terms:
      - {term: constant, value: 4.0}
      - {term: control_cost, weight: -1.0}
      - {term: constant, value: 1.0}
termination:
  healthy:
    - {joint: rootz, min: 0.8, max: 2.0}
    - {joint: rooty, min: -1.0, max: 1.0}
