# The problems of this package (its package.xml exports this file to pgmorl_sim's registry).
# Run settings: config/<file name>.yaml (config_dir, default config), e.g. config/mo_halfcheetah_v5.yaml.
problems:
  - yaml: problems/mo_halfcheetah_v5.yaml      # declared: no C++ (docs/PROBLEM_YAML.md)
  - library: pgmorl_example_cpp_problems       # C++: src/swimmer_radial.cpp, loaded at run time
    model_dir: ../../pgmorl_sim/models          # its model_file is pgmorl_sim's swimmer.xml
