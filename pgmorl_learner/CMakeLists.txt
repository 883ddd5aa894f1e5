cmake_minimum_required(VERSION 3.10)
project(pgmorl_learner)
# pgmorl_mopg: the ROS-free MOPG learner library (vector-value PPO); the META core; learner_node
# (the ROS shell) and its rostests at the end.
find_package(catkin REQUIRED COMPONENTS pgmorl pgmorl_msgs pgmorl_sim roscpp actionlib)
catkin_package(
  INCLUDE_DIRS include
  LIBRARIES pgmorl_mopg pgmorl_meta_tasks pgmorl_meta_core pgmorl_hyper_core pgmorl_learner_goals
  CATKIN_DEPENDS pgmorl pgmorl_msgs pgmorl_sim roscpp actionlib)
include_directories(include ${catkin_INCLUDE_DIRS})

# ---- pgmorl_mopg (ROS-free and simulator-free: pgmorl_core and the header pgmorl_sim/trajectory.h) ----
# Other packages are linked through what catkin exports (pgmorl_LIBRARIES, pgmorl_sim_LIBRARIES,
# catkin_LIBRARIES), which also works when each package is built on its own (catkin_make_isolated,
# catkin build), not only inside one catkin_make project.
add_library(pgmorl_mopg src/mopg.cpp src/mopg_task.cpp)
target_include_directories(pgmorl_mopg PUBLIC include ${catkin_INCLUDE_DIRS})
target_link_libraries(pgmorl_mopg PUBLIC ${pgmorl_LIBRARIES})

# ---- pgmorl_meta: the META baseline (MAML-TRPO meta-policy over preferences), ROS-free ----
# pgmorl_meta_tasks: META's settings and task messages with their checks, simulator-free (the
# evolution's library dispatches META's tasks without linking physics)
add_library(pgmorl_meta_tasks src/meta_tasks.cpp)
target_include_directories(pgmorl_meta_tasks PUBLIC include)
target_link_libraries(pgmorl_meta_tasks PUBLIC ${pgmorl_LIBRARIES})
add_library(pgmorl_meta_core src/meta_math.cpp src/meta.cpp)
target_include_directories(pgmorl_meta_core PUBLIC include)
# META drives the MuJoCo problems itself (in-process rollouts and evaluation)
target_link_libraries(pgmorl_meta_core PUBLIC pgmorl_meta_tasks pgmorl_mopg ${pgmorl_sim_LIBRARIES})
add_executable(pgmorl_meta src/meta_main.cpp)
target_link_libraries(pgmorl_meta pgmorl_meta_core)

# ---- pgmorl_hyper: a hypernetwork over preferences trained by MOPG iterations, ROS-free ----
add_library(pgmorl_hyper_core src/hyper.cpp)
target_include_directories(pgmorl_hyper_core PUBLIC include)
target_link_libraries(pgmorl_hyper_core PUBLIC pgmorl_mopg ${pgmorl_sim_LIBRARIES})
add_executable(pgmorl_hyper src/hyper_main.cpp)
target_link_libraries(pgmorl_hyper pgmorl_hyper_core)

# ---- benchmark program (bench/bench_mopg.cpp) ----
# The PyTorch reference trainer is not part of this repository: PGMORL_TORCH_REF_DIR names its
# folder (cmake -DPGMORL_TORCH_REF_DIR=...); unset, the benches run our learner alone.
set(PGMORL_TORCH_REF_DIR "" CACHE PATH "folder of the optional PyTorch reference trainer (torch_ref)")
add_executable(bench_mopg bench/bench_mopg.cpp)
target_link_libraries(bench_mopg pgmorl_mopg ${pgmorl_sim_LIBRARIES})
target_compile_definitions(bench_mopg PRIVATE PGMORL_TORCH_REF_DIR="${PGMORL_TORCH_REF_DIR}")
# bench_parity (learning parity against the same trainer) lives in pgmorl_evolution: it takes its
# settings from config/<problem>.yaml through that package's loader

install(TARGETS pgmorl_mopg pgmorl_meta_tasks pgmorl_meta_core pgmorl_meta pgmorl_hyper_core pgmorl_hyper bench_mopg
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/ DESTINATION ${CATKIN_GLOBAL_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  # the learner's tests run it on the real in-process simulator
  pgmorl_add_gtest(test_mopg test/test_mopg.cpp LIBS pgmorl_mopg ${pgmorl_sim_LIBRARIES})
  pgmorl_add_gtest(test_mopg_learning test/test_mopg_learning.cpp LIBS pgmorl_mopg ${pgmorl_sim_LIBRARIES})
  pgmorl_add_gtest(test_mopg_memory test/test_mopg_memory.cpp LIBS pgmorl_mopg ${pgmorl_sim_LIBRARIES})
  pgmorl_add_gtest(test_mopg_task test/test_mopg_task.cpp LIBS pgmorl_mopg ${pgmorl_sim_LIBRARIES})
  pgmorl_add_gtest(test_meta_math test/test_meta_math.cpp LIBS pgmorl_meta_core)
  pgmorl_add_gtest(test_hyper test/test_hyper.cpp LIBS pgmorl_hyper_core)
  if(TARGET test_hyper)
    target_compile_definitions(test_hyper PRIVATE PGMORL_HYPER_BIN="$<TARGET_FILE:pgmorl_hyper>")
    add_dependencies(test_hyper pgmorl_hyper)
  endif()
  # (the Task messages' META modes too: roscpp serialisation and pgmorl's message conversions)
  pgmorl_add_gtest(test_meta_run test/test_meta_run.cpp LIBS pgmorl_meta_core ${catkin_LIBRARIES})
  if(TARGET test_meta_run)
    target_compile_definitions(test_meta_run PRIVATE PGMORL_META_BIN="$<TARGET_FILE:pgmorl_meta>")
    add_dependencies(test_meta_run pgmorl_meta ${catkin_EXPORTED_TARGETS})
  endif()
  if(TEST _ctest_pgmorl_learner_gtest_test_mopg_learning)
    set_tests_properties(_ctest_pgmorl_learner_gtest_test_mopg_learning PROPERTIES TIMEOUT 300)
  endif()
endif()

# ---- learner_node: node targets and rostests ----
# pgmorl_ros (root) and pgmorl_sim_ros (pgmorl_sim) come with ${catkin_LIBRARIES}.
# pgmorl_learner_goals: the checks of the node's parameters and of every goal (goal_validation.h),
# without a node; exported, so that the evolution's tests ask what a learner would refuse.
add_library(pgmorl_learner_goals src/learner_goal_validation.cpp)
target_include_directories(pgmorl_learner_goals PUBLIC include ${catkin_INCLUDE_DIRS})
target_link_libraries(pgmorl_learner_goals PUBLIC pgmorl_mopg pgmorl_meta_core ${catkin_LIBRARIES})
add_dependencies(pgmorl_learner_goals ${catkin_EXPORTED_TARGETS})
# the node's parts, one file each: sim_node client, MOPG task, META task, action server shell
add_library(pgmorl_learner_server src/sim_client.cpp src/learner_server_mopg.cpp src/learner_server_meta.cpp
  src/learner_server.cpp)
target_include_directories(pgmorl_learner_server PUBLIC include src ${catkin_INCLUDE_DIRS})
target_link_libraries(pgmorl_learner_server PUBLIC pgmorl_learner_goals pgmorl_mopg pgmorl_meta_core ${catkin_LIBRARIES})
add_dependencies(pgmorl_learner_server ${catkin_EXPORTED_TARGETS})
add_executable(learner_node src/learner_node.cpp)
target_link_libraries(learner_node PRIVATE pgmorl_learner_server)
add_executable(bench_learner_node bench/bench_learner_node.cpp)
target_link_libraries(bench_learner_node PRIVATE ${catkin_LIBRARIES})
add_dependencies(bench_learner_node ${catkin_EXPORTED_TARGETS})
install(TARGETS pgmorl_learner_goals pgmorl_learner_server learner_node bench_learner_node
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  # the Task action's converters: round trips, no roscore
  pgmorl_add_gtest(test_learner_conversions test/test_learner_conversions.cpp LIBS pgmorl_mopg ${catkin_LIBRARIES})
  if(TARGET test_learner_conversions)
    add_dependencies(test_learner_conversions ${catkin_EXPORTED_TARGETS})
    # the test compares LearnerConfig.msg (one of the message files pgmorl_msgs exports) with the settings
    set(PGMORL_LEARNER_CONFIG_MSG "")
    foreach(msg ${pgmorl_msgs_MESSAGE_FILES})
      if(msg MATCHES "/LearnerConfig\\.msg$")
        set(PGMORL_LEARNER_CONFIG_MSG "${msg}")
      endif()
    endforeach()
    target_compile_definitions(test_learner_conversions PRIVATE PGMORL_LEARNER_CONFIG_MSG="${PGMORL_LEARNER_CONFIG_MSG}")
  endif()
  # the result and the sim_node's evaluation answer through their converters, hand-built good and bad
  pgmorl_add_gtest(test_learner_boundary test/test_learner_boundary.cpp LIBS pgmorl_learner_goals ${catkin_LIBRARIES})
  add_rostest_gtest(test_learner_node test/learner_node.test test/test_learner_node.cpp)
  target_link_libraries(test_learner_node pgmorl_learner_server ${catkin_LIBRARIES})
  add_dependencies(test_learner_node learner_node)
  pgmorl_depend_on(test_learner_node sim_node)
  # a sim_node stopped (SIGSTOP) mid-goal: the goal ends ABORTED after ~sim_call_timeout, the learner recovers
  add_rostest_gtest(test_learner_timeout test/learner_timeout.test test/test_learner_timeout.cpp)
  target_link_libraries(test_learner_timeout pgmorl_learner_server ${catkin_LIBRARIES})
  pgmorl_executable(PGMORL_SIM_NODE_PATH pgmorl_sim sim_node)
  target_compile_definitions(test_learner_timeout PRIVATE SIM_NODE_BIN="${PGMORL_SIM_NODE_PATH}")
  add_dependencies(test_learner_timeout learner_node)
  pgmorl_depend_on(test_learner_timeout sim_node)
  # bad parameters refused by the learner_node binary (exit 1, message naming the key)
  add_rostest_gtest(test_learner_args test/learner_args.test test/test_learner_args.cpp)
  target_link_libraries(test_learner_args ${catkin_LIBRARIES})
  target_compile_definitions(test_learner_args PRIVATE LEARNER_NODE_BIN="$<TARGET_FILE:learner_node>")
  add_dependencies(test_learner_args learner_node)
endif()
# ---- end of learner_node ----
