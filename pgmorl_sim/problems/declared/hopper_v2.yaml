# MO-Hopper-v2 declared (docs/PROBLEM_YAML.md); steps bit for bit like the C++ class (docs/PROBLEMS.md).
name: MO-Hopper-v2-declared
description: Hopper with running speed and jumping height, both paying a small control cost.
model: ../../models/hopper.xml
timestep: 0.002
frame_skip: 5
horizon: 500
observation:
  - {field: qpos, from: 1}
  - {field: qvel, clip: [-10, 10]}
action:
  low: [-2, -2, -4]
  high: [2, 2, 4]
# the common part c = 1 - 2e-4 |a|^2 is summed first, then added (a group, as the C++ rounds it)
objectives:
  - name: Running Speed                  # 1.5 v + c
    terms:
      - {term: velocity, joint: rootx, weight: 1.5}
      - term: sum
        terms:
          - {term: constant, value: 1.0}
          - {term: control_cost, weight: -2.0e-4, fma: true}
  - name: Jumping Height                 # 12 (h - 1.25) + c
    terms:
      - {term: position, joint: rootz, relative_to: start, weight: 12.0}
      - term: sum
        terms:
          - {term: constant, value: 1.0}
          - {term: control_cost, weight: -2.0e-4, fma: true}
termination:
  healthy:
    - {joint: rootz, min: 0.4}
    - {joint: [rooty, thigh_joint, leg_joint, foot_joint], abs: true, max: {deg: 90}}
