<?xml version="1.0"?>
<package format="2">
  <name>pgmorl_sim</name>
  <version>0.1.0</version>
  <description>The seven multi-objective MuJoCo benchmark problems (ROS-free library pgmorl_envs) and sim_node.</description>
  <maintainer email="dev@example.com">pgmorl developers</maintainer>
  <license>MIT</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>pgmorl</depend>
  <depend>pgmorl_msgs</depend>
  <depend>roscpp</depend>
  <depend>std_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>libmujoco-dev</depend>
  <depend>yaml-cpp</depend>
  <test_depend>rostest</test_depend>
  <export>
    <!-- the problems of this package; any package that depends on pgmorl_sim exports its own the same way -->
    <pgmorl_sim problems="${prefix}/problems.yaml"/>
  </export>
</package>
