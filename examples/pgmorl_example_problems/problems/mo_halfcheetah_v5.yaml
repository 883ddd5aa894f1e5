# mo-halfcheetah-v5, the MO-Gymnasium definition that MORL libraries use, on pgmorl's HalfCheetah
# model: objectives forward velocity of the root and -sum(a^2), 1000 steps, no termination.
# Each objective gets a constant per step (1 and 6) so that its episode return is positive: PGMORL's
# archive and hypervolume take the origin as reference point, and -sum(a^2) is never above 0. With
# a fixed 1000-step episode the shift adds the same 1000 and 6000 to every policy's returns, so it
# changes no comparison and no Pareto set; our hypervolume is MO-Gymnasium's with the reference
# point (-1000, -6000).
# Other differences from MO-Gymnasium: our model is the MuJoCo 2.0-era half_cheetah.xml of
# pgmorl_sim, and the reset noise is uniform +-0.1 on qpos and qvel (Gymnasium draws the qvel noise
# from a normal law).
name: mo-halfcheetah-v5
description: HalfCheetah running fast against the energy it spends, as MO-Gymnasium defines it.
model: ../../../pgmorl_sim/models/half_cheetah.xml
timestep: 0.01
frame_skip: 5
horizon: 1000
observation:
  - {field: qpos, from: 1}
  - {field: qvel}
action:
  low: -1
  high: 1
objectives:
  - name: Forward Velocity
    terms:
      - {term: velocity, joint: rootx}
      - {term: constant, value: 1.0}
  - name: Energy
    terms:
      - {term: control_cost, weight: -1.0}
      - {term: constant, value: 6.0}
reset_noise: {qpos: 0.1, qvel: 0.1}
