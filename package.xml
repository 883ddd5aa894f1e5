<?xml version="1.0"?>
<package format="2">
  <name>pgmorl</name>
  <version>0.1.0</version>
  <description>PGMORL: ROS-free core (Pareto mathematics, policy network, normalisers) and graph-level launch, config and tests.</description>
  <maintainer email="dev@example.com">pgmorl developers</maintainer>
  <license>MIT</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>pgmorl_msgs</depend>
  <depend>visualization_msgs</depend>
  <build_depend>eigen</build_depend>
  <depend>libqhull</depend>
  <exec_depend>rosbag</exec_depend>
  <!-- rviz (launch/replay.launch rviz:=true) is optional: scripts/install_deps.sh with the rviz option -->
  <test_depend>rostest</test_depend>
  <test_depend>rosbag</test_depend>
</package>
