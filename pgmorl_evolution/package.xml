<?xml version="1.0"?>
<package format="2">
  <name>pgmorl_evolution</name>
  <version>0.1.0</version>
  <description>PGMORL evolution (prediction model, task selection, baselines; ROS-free library) and evolution_node.</description>
  <maintainer email="dev@example.com">pgmorl developers</maintainer>
  <license>MIT</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>pgmorl</depend>
  <depend>pgmorl_msgs</depend>
  <depend>pgmorl_sim</depend>
  <depend>pgmorl_learner</depend>
  <depend>roscpp</depend>
  <depend>actionlib</depend>
  <depend>rosbag</depend>
  <depend>std_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>dynamic_reconfigure</depend>
  <depend>yaml-cpp</depend>
  <depend>libnlopt-cxx-dev</depend>
  <depend>liblapack-dev</depend>
  <test_depend>rostest</test_depend>
</package>
