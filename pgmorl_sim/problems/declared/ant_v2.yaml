# MO-Ant-v2 declared (docs/PROBLEM_YAML.md); steps bit for bit like the C++ class (docs/PROBLEMS.md).
name: MO-Ant-v2-declared
description: Ant with x-axis and y-axis speed of the torso frame origin; ends only when unstable.
model: ../../models/ant.xml
timestep: 0.01
frame_skip: 5
horizon: 500
observation:
  - {field: qpos, from: 2}
  - {field: qvel}
action:
  low: -1
  high: 1
# c = -0.5 |a|^2 + 1 (one fused multiply-add) is summed first, then added to each speed, as the
# compiled C++ rounds it
objectives:
  - name: X-Axis Speed                   # v_x + c
    terms:
      - {term: velocity, body: torso, axis: x}
      - term: sum
        terms:
          - {term: constant, value: 1.0}
          - {term: control_cost, weight: -0.5, fma: true}
  - name: Y-Axis Speed                   # v_y + c
    terms:
      - {term: velocity, body: torso, axis: y}
      - term: sum
        terms:
          - {term: constant, value: 1.0}
          - {term: control_cost, weight: -0.5, fma: true}
