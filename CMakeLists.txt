cmake_minimum_required(VERSION 3.10)
project(pgmorl)
# Root package: the ROS-free core library shared by all nodes (Pareto mathematics, policy
# network, normalisers, policy state) plus graph-level launch files, config and tests.
# The pgmorl_* sub-packages are separate catkin packages: never add_subdirectory() them.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra)

find_package(catkin REQUIRED COMPONENTS roscpp pgmorl_msgs)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES pgmorl_core pgmorl_ros
  CATKIN_DEPENDS roscpp pgmorl_msgs
  DEPENDS EIGEN3
  CFG_EXTRAS pgmorl-extras.cmake)

include_directories(include ${EIGEN3_INCLUDE_DIRS})
# catkin headers are added per target (pgmorl_ros only), so pgmorl_core cannot pick up ROS by accident

# ---- core library (ROS-free: Eigen + std only) ----
file(GLOB PGMORL_CORE_SOURCES CONFIGURE_DEPENDS src/core/*.cpp)
add_library(pgmorl_core ${PGMORL_CORE_SOURCES})
target_link_libraries(pgmorl_core Eigen3::Eigen)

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
file(GLOB PGMORL_BENCHES CONFIGURE_DEPENDS bench/*.cpp)
foreach(src ${PGMORL_BENCHES})
  get_filename_component(n ${src} NAME_WE)
  add_executable(${n} ${src})
  target_link_libraries(${n} pgmorl_core)
endforeach()

install(TARGETS pgmorl_core pgmorl_ros
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(DIRECTORY include/ DESTINATION ${CATKIN_GLOBAL_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  # every test/unit/test_*.cpp is one gtest executable linked to the core
  file(GLOB PGMORL_UNIT_TESTS CONFIGURE_DEPENDS test/unit/test_*.cpp)
  foreach(src ${PGMORL_UNIT_TESTS})
    get_filename_component(n ${src} NAME_WE)
    catkin_add_gtest(${n} ${src} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    if(TARGET ${n})
      target_link_libraries(${n} pgmorl_core)
    endif()
  endforeach()
  # ROS-linked tests (converters) live under test/ros/ and link pgmorl_ros
  catkin_add_gtest(test_ros_conversions test/ros/test_ros_conversions.cpp WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  if(TARGET test_ros_conversions)
    target_link_libraries(test_ros_conversions pgmorl_ros)
  endif()
endif()
