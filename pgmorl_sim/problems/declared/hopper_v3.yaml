# MO-Hopper-v3 declared (docs/PROBLEM_YAML.md); steps bit for bit like the C++ class (docs/PROBLEMS.md).
name: MO-Hopper-v3-declared
description: Hopper with running speed, jumping height and energy efficiency.
model: ../../models/hopper.xml
timestep: 0.002
frame_skip: 5
horizon: 500
observation:
  - {field: qpos, from: 1}              # qpos[1:]: height, torso angle, three joint angles
  - {field: qvel, clip: [-10, 10]}
action:
  low: [-2, -2, -4]
  high: [2, 2, 4]
objectives:
  - name: Running Speed                  # 1.5 v + 1
    terms:
      - {term: velocity, joint: rootx, weight: 1.5}
      - {term: constant, value: 1.0}
  - name: Jumping Height                 # 12 (h - 1.25) + 1; rootz starts at its ref, 1.25
    terms:
      - {term: position, joint: rootz, relative_to: start, weight: 12.0}
      - {term: constant, value: 1.0}
  - name: Energy Efficiency              # 4 - |a|^2 + 1
    terms:
      - {term: constant, value: 4.0}
      - {term: control_cost, weight: -1.0}
      - {term: constant, value: 1.0}
termination:
  healthy:                               # ends on the first step where one of these fails
    - {joint: rootz, min: 0.4}
    - {joint: [rooty, thigh_joint, leg_joint, foot_joint], abs: true, max: {deg: 90}}
