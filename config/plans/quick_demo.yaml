# A few minutes: PGMORL and RANDOM on MO-Swimmer-v2, quick profile, one seed each.
#   scripts/experiment.sh config/plans/quick_demo.yaml
output_root: ~/pgmorl_runs
profile: quick
runs:
  - problems: [swimmer_v2]
    algorithms: [pgmorl, random]
    seeds: [0]
