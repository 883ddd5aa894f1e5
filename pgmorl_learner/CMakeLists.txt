cmake_minimum_required(VERSION 3.10)
project(pgmorl_learner)
# pgmorl_mopg: the ROS-free MOPG learner library (vector-value PPO). learner_node (ROS shell) is
# appended in the marked block at the end by the "ros" engineer.
find_package(catkin REQUIRED COMPONENTS pgmorl pgmorl_msgs pgmorl_sim roscpp actionlib)
catkin_package(
  INCLUDE_DIRS include
  LIBRARIES pgmorl_mopg
  CATKIN_DEPENDS pgmorl pgmorl_msgs pgmorl_sim roscpp actionlib)
include_directories(include ${catkin_INCLUDE_DIRS})

# ---- pgmorl_mopg (ROS-free: pgmorl_envs + pgmorl_core) ----
# pgmorl_envs is linked by target name (one CMake project under catkin_make), so it is built first.
add_library(pgmorl_mopg src/mopg.cpp)
target_include_directories(pgmorl_mopg PUBLIC include)
target_link_libraries(pgmorl_mopg PUBLIC pgmorl_envs)

# ---- benchmark program (bench/bench_mopg.cpp) ----
if(EXISTS ${PROJECT_SOURCE_DIR}/bench/bench_mopg.cpp)
add_executable(bench_mopg bench/bench_mopg.cpp)
target_link_libraries(bench_mopg pgmorl_mopg)
# ../shared/bench/torch_ref relative to the repository root (optional at run time)
get_filename_component(PGMORL_REPO_ROOT "${PROJECT_SOURCE_DIR}/.." REALPATH)
target_compile_definitions(bench_mopg PRIVATE PGMORL_TORCH_REF_DIR="${PGMORL_REPO_ROOT}/../shared/bench/torch_ref")
endif()

install(TARGETS pgmorl_mopg
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/ DESTINATION ${CATKIN_GLOBAL_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  pgmorl_add_gtest(test_mopg test/test_mopg.cpp LIBS pgmorl_mopg)
  pgmorl_add_gtest(test_mopg_learning test/test_mopg_learning.cpp LIBS pgmorl_mopg)
  if(TEST _ctest_pgmorl_learner_gtest_test_mopg_learning)
    set_tests_properties(_ctest_pgmorl_learner_gtest_test_mopg_learning PROPERTIES TIMEOUT 300)
  endif()
endif()

# ==== BEGIN learner_node block (owned by the "ros" engineer: node targets, rostests) ====
# ==== END learner_node block ====
