# Our Table 1 at the paper's budget (supplement Table 2), in the order the runs are worth having:
# PGMORL once on every problem, then the five algorithms x six seeds on Swimmer and HalfCheetah,
# then more Hopper-v3 seeds and Humanoid (~120 M env steps); then six seeds of the problems whose
# density or HV needs a spread over seeds (Walker2d, Hopper-v3, Hopper-v2, then Ant at ~2 h a
# seed); then Humanoid to three seeds, the baselines on Walker2d and Hopper-v2 (three seeds), META there
# (one seed), and the baselines on Hopper-v3 and Ant (one seed). Days of 2-core time in all: stop with
# Ctrl-C whenever, and the same command continues where it stopped.
#   nohup scripts/experiment.sh config/plans/table1.yaml > table1.log 2>&1 &
output_root: ~/pgmorl_runs
profile: paper
nice: 19
runs:
  - problems: [swimmer_v2, half_cheetah_v2, walker2d_v2, hopper_v2]
    seeds: [0]
  - problems: [swimmer_v2]
    algorithms: [ra, pfa, moead, random]
    seeds: [0]
  - problems: [half_cheetah_v2]
    algorithms: [ra, pfa, moead, random]
    seeds: [0]
  - problems: [swimmer_v2, half_cheetah_v2]
    algorithms: [pgmorl, ra, pfa, moead, random]
    seeds: 1-5
  - problems: [ant_v2, hopper_v3]
    seeds: [0]
  - problems: [hopper_v3]
    seeds: [1, 2]
  - problems: [humanoid_v2]
    seeds: [0]
  - problems: [walker2d_v2, hopper_v2]
    seeds: 1-5
  - problems: [hopper_v3]
    seeds: 3-5
  - problems: [ant_v2]
    seeds: 1-5
  - problems: [swimmer_v2, half_cheetah_v2]
    algorithms: [meta]
    seeds: 0-2
  - problems: [humanoid_v2]
    seeds: [1, 2]
  - problems: [walker2d_v2, hopper_v2]
    algorithms: [ra, pfa, moead, random]
    seeds: 0-2
  - problems: [walker2d_v2, hopper_v2]
    algorithms: [meta]
    seeds: [0]
  - problems: [hopper_v3]
    algorithms: [ra, moead, random]
    seeds: [0]
  - problems: [ant_v2]
    algorithms: [ra, pfa, moead, random]
    seeds: [0]
