cmake_minimum_required(VERSION 3.10)
project(pgmorl_example_problems)
# Two problems for pgmorl that live outside its sources: problems/mo_halfcheetah_v5.yaml (declared)
# and the C++ library below. Nothing in pgmorl is rebuilt for them: pgmorl_sim's registry finds them
# through this package's package.xml export at run time.

find_package(catkin REQUIRED COMPONENTS pgmorl_sim)
catkin_package()

include_directories(${catkin_INCLUDE_DIRS})

# the C++ problem library (problems.yaml names it; the registry loads it with dlopen)
add_library(pgmorl_example_cpp_problems SHARED src/swimmer_radial.cpp)
target_link_libraries(pgmorl_example_cpp_problems ${catkin_LIBRARIES})

install(TARGETS pgmorl_example_cpp_problems LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(FILES problems.yaml package.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY problems config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  find_package(catkin REQUIRED COMPONENTS pgmorl_sim pgmorl_msgs std_msgs)
  include_directories(${catkin_INCLUDE_DIRS})
  # each problem's quick profile end to end through run.launch, as a user runs it
  add_rostest_gtest(test_example_quick_runs test/example_quick_runs.test test/test_example_quick_runs.cpp)
  target_link_libraries(test_example_quick_runs ${catkin_LIBRARIES})
  add_dependencies(test_example_quick_runs pgmorl_example_cpp_problems)
  if(TARGET test_example_quick_runs)
    target_link_libraries(test_example_quick_runs ${catkin_LIBRARIES})
  endif()
endif()

if(CATKIN_ENABLE_TESTING)
  # docs/OWN_PROBLEM.md followed command by command in a fresh workspace (the package's own folder
  # is two levels below the repository root)
  add_test(NAME own_problem_tutorial
    COMMAND ${PROJECT_SOURCE_DIR}/test/tutorial.sh ${PROJECT_SOURCE_DIR}/../..)
  set_tests_properties(own_problem_tutorial PROPERTIES TIMEOUT 900)
endif()
