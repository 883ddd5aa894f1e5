cmake_minimum_required(VERSION 3.10)
project(pgmorl)
# Root package: the ROS-free core library shared by all nodes (Pareto mathematics, policy
# network, normalisers, policy state) plus graph-level launch files, config and tests.
# The pgmorl_* sub-packages are separate catkin packages: never add_subdirectory() them.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra)

find_package(catkin REQUIRED COMPONENTS roscpp pgmorl_msgs visualization_msgs)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES pgmorl_core pgmorl_ros pgmorl_analysis
  CATKIN_DEPENDS roscpp pgmorl_msgs visualization_msgs
  DEPENDS EIGEN3
  CFG_EXTRAS pgmorl-extras.cmake)

# the workspace's setup.bash keeps a bare roslaunch on the loopback (ROS_IP=127.0.0.1 unless chosen)
catkin_add_env_hooks(10.pgmorl_loopback SHELLS sh DIRECTORY ${PROJECT_SOURCE_DIR}/cmake/env-hooks)

include_directories(include ${EIGEN3_INCLUDE_DIRS})
# catkin headers are added per target (pgmorl_ros only), so pgmorl_core cannot pick up ROS by accident

# ---- build provenance: the commit (and whether tracked files differed from it), compiler and flags,
# as text in the package's share folder, brought up to date by every build; the runs copy it into
# their folders (pgmorl::buildInfo) ----
string(TOUPPER "${CMAKE_BUILD_TYPE}" PGMORL_BUILD_TYPE_UPPER)
set(PGMORL_BUILD_INFO ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_SHARE_DESTINATION}/build_info.txt)
add_custom_target(pgmorl_build_info ALL
  COMMAND ${CMAKE_COMMAND} -DREPO=${PROJECT_SOURCE_DIR} -DOUT=${PGMORL_BUILD_INFO}
          "-DFLAGS=${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${PGMORL_BUILD_TYPE_UPPER}}"
          "-DCOMPILER=${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}" -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
          -P ${PROJECT_SOURCE_DIR}/cmake/build_info.cmake
  VERBATIM)

# ---- core library (ROS-free: Eigen + std only) ----
file(GLOB PGMORL_CORE_SOURCES CONFIGURE_DEPENDS src/core/*.cpp)
add_library(pgmorl_core ${PGMORL_CORE_SOURCES})
target_link_libraries(pgmorl_core Eigen3::Eigen)
set_source_files_properties(src/core/build_info.cpp PROPERTIES
  COMPILE_DEFINITIONS "PGMORL_BUILD_INFO_PATH=\"${PGMORL_BUILD_INFO}\"")
add_dependencies(pgmorl_core pgmorl_build_info)

# ---- Pareto analysis library (ROS-free: families by embedding + k-means, continuous front with
# qhull's Delaunay triangulation, policy blending); exported with the package (the evolution's ~pick
# interpolates with it) ----
find_package(Qhull CONFIG REQUIRED)
file(GLOB PGMORL_ANALYSIS_SOURCES CONFIGURE_DEPENDS src/analysis/*.cpp)
add_library(pgmorl_analysis ${PGMORL_ANALYSIS_SOURCES})
target_link_libraries(pgmorl_analysis PUBLIC pgmorl_core Qhull::qhull_r)

# ---- ROS converter library: core types <-> pgmorl_msgs (the only root code that sees ROS) ----
file(GLOB PGMORL_ROS_SOURCES CONFIGURE_DEPENDS src/ros/*.cpp)
add_library(pgmorl_ros ${PGMORL_ROS_SOURCES})
target_include_directories(pgmorl_ros SYSTEM PUBLIC ${catkin_INCLUDE_DIRS})
target_link_libraries(pgmorl_ros pgmorl_core ${catkin_LIBRARIES})
add_dependencies(pgmorl_ros ${catkin_EXPORTED_TARGETS})

# ---- command-line tools (tools/<name>.cpp -> pgmorl_<name>) and benchmarks (bench/<name>.cpp) ----
file(GLOB PGMORL_TOOLS CONFIGURE_DEPENDS tools/*.cpp)
foreach(src ${PGMORL_TOOLS})
  get_filename_component(n ${src} NAME_WE)
  add_executable(pgmorl_${n} ${src})
  target_link_libraries(pgmorl_${n} pgmorl_core)
endforeach()
# pgmorl_pick also returns blended policies between archive members
target_link_libraries(pgmorl_pick pgmorl_analysis)
file(GLOB PGMORL_BENCHES CONFIGURE_DEPENDS bench/*.cpp)
foreach(src ${PGMORL_BENCHES})
  get_filename_component(n ${src} NAME_WE)
  add_executable(${n} ${src})
  target_link_libraries(${n} pgmorl_core)
endforeach()
target_link_libraries(bench_tsne pgmorl_analysis)

# ---- workflow nodes: src/nodes/<name>.cpp -> node <name> ----
add_executable(front_markers src/nodes/front_markers.cpp)
target_include_directories(front_markers SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(front_markers ${catkin_LIBRARIES})
add_dependencies(front_markers ${catkin_EXPORTED_TARGETS})
install(TARGETS front_markers RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(PROGRAMS scripts/pgmorl_plot_bag.py DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

install(TARGETS pgmorl_core pgmorl_ros pgmorl_analysis
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
# the test-support headers serve this repository's tests only; they are not part of the installed API
install(DIRECTORY include/ DESTINATION ${CATKIN_GLOBAL_INCLUDE_DESTINATION} PATTERN "test_support" EXCLUDE)

if(CATKIN_ENABLE_TESTING)
  # every test/unit/test_*.cpp is one gtest executable linked to the core
  file(GLOB PGMORL_UNIT_TESTS CONFIGURE_DEPENDS test/unit/test_*.cpp)
  foreach(src ${PGMORL_UNIT_TESTS})
    get_filename_component(n ${src} NAME_WE)
    catkin_add_gtest(${n} ${src} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    if(TARGET ${n})
      target_link_libraries(${n} pgmorl_core pgmorl_analysis)
    endif()
  endforeach()
  # the ONNX export checked with Debian's python3-onnx through the tool
  if(TARGET test_onnx_export)
    target_compile_definitions(test_onnx_export PRIVATE PGMORL_EXPORT_BIN="$<TARGET_FILE:pgmorl_export>")
    add_dependencies(test_onnx_export pgmorl_export)
  endif()
  # the scripts' ROS environment keeps the master and the nodes on the loopback (real roscore, ss)
  catkin_add_gtest(test_loopback test/ros/test_loopback.cpp WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  if(TARGET test_loopback)
    target_compile_definitions(test_loopback PRIVATE PGMORL_REPO="${PROJECT_SOURCE_DIR}"
                                                     PGMORL_DEVEL_SETUP="${CATKIN_DEVEL_PREFIX}/setup.bash")
    add_dependencies(test_loopback front_markers)
  endif()
  # ROS-linked tests (converters) live under test/ros/ and link pgmorl_ros
  catkin_add_gtest(test_ros_conversions test/ros/test_ros_conversions.cpp WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  if(TARGET test_ros_conversions)
    target_link_libraries(test_ros_conversions pgmorl_ros)
  endif()
  # workflow: markers from fronts, bag replay through launch/replay.launch, a SIGKILLed rosbag record recovered
  find_package(rostest REQUIRED)
  find_package(rosbag REQUIRED)
  add_rostest_gtest(test_front_markers test/ros/front_markers.test test/ros/test_front_markers.cpp)
  target_include_directories(test_front_markers SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_front_markers ${catkin_LIBRARIES})
  add_dependencies(test_front_markers front_markers)
  target_compile_definitions(test_front_markers PRIVATE PGMORL_FRONT_MARKERS="$<TARGET_FILE:front_markers>")
  add_rostest_gtest(test_replay test/ros/replay.test test/ros/test_replay.cpp)
  target_include_directories(test_replay SYSTEM PRIVATE ${catkin_INCLUDE_DIRS} ${rosbag_INCLUDE_DIRS})
  target_link_libraries(test_replay ${catkin_LIBRARIES} ${rosbag_LIBRARIES})
  target_compile_definitions(test_replay PRIVATE PGMORL_PLOT_BAG="${PROJECT_SOURCE_DIR}/scripts/pgmorl_plot_bag.py")
  add_dependencies(test_replay front_markers)
  # workflow: scripts/pgmorl_plot_bag.py on bags written by the test (no master needed)
  catkin_add_gtest(test_plot_bag test/ros/test_plot_bag.cpp WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  if(TARGET test_plot_bag)
    target_include_directories(test_plot_bag SYSTEM PRIVATE ${catkin_INCLUDE_DIRS} ${rosbag_INCLUDE_DIRS})
    target_link_libraries(test_plot_bag ${catkin_LIBRARIES} ${rosbag_LIBRARIES})
    target_compile_definitions(test_plot_bag PRIVATE PGMORL_PLOT_BAG="${PROJECT_SOURCE_DIR}/scripts/pgmorl_plot_bag.py")
    add_dependencies(test_plot_bag ${catkin_EXPORTED_TARGETS})
  endif()
  # durability of a whole run, through scripts/run.sh on the built workspace: a run whose folder is a
  # tmpfs too small for it ends naming the file and leaves no truncated file and no run_summary.txt;
  # a run SIGKILLed (the whole graph) at seeded random moments and resumed ends byte-identical to an
  # uninterrupted one. Exit 77 (skipped, with a message) where a tmpfs cannot be mounted.
  add_test(NAME durable_full_disk
    COMMAND bash ${PROJECT_SOURCE_DIR}/test/durable/full_disk.sh ${CATKIN_DEVEL_PREFIX}/setup.bash)
  set_tests_properties(durable_full_disk PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
  add_test(NAME durable_kill_resume
    COMMAND bash ${PROJECT_SOURCE_DIR}/test/durable/kill_resume.sh ${CATKIN_DEVEL_PREFIX}/setup.bash)
  set_tests_properties(durable_kill_resume PROPERTIES TIMEOUT 900)
endif()
