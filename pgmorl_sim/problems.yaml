# The problems of package pgmorl_sim, found by the registry through package.xml's export
# <pgmorl_sim problems="${prefix}/problems.yaml"/> like any other package's (docs/OWN_PROBLEM.md).
# config_dir: where run.launch finds config/<file name>.yaml of these problems, relative to this
# file; this repository keeps the seven problems' run settings in its root package.
config_dir: ../config
problems:
  - library: pgmorl_builtin_problems   # the seven PGMORL problems (src/problems/builtin_problems.cpp)
    model_dir: models
