# MO-Swimmer-v2 declared (docs/PROBLEM_YAML.md); steps bit for bit like the C++ class (docs/PROBLEMS.md).
name: MO-Swimmer-v2-declared
description: Swimmer with forward speed and energy efficiency; never terminates.
model: ../../models/swimmer.xml
timestep: 0.01
frame_skip: 4
horizon: 500
observation:
  - {field: qpos, from: 2}
  - {field: qvel}
action:
  low: -1
  high: 1
objectives:
  - name: Forward Speed                  # v
    terms:
      - {term: velocity, joint: slider1}
  - name: Energy Efficiency              # 0.3 - 0.15 |a|^2
    terms:
      - {term: constant, value: 0.3}
      - {term: control_cost, weight: -0.15, fma: true}
