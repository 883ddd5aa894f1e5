<?xml version="1.0"?>
<package format="2">
  <name>pgmorl_learner</name>
  <version>0.1.0</version>
  <description>MOPG: vector-value PPO (ROS-free library) and learner_node.</description>
  <maintainer email="dev@example.com">pgmorl developers</maintainer>
  <license>MIT</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>pgmorl</depend>
  <depend>pgmorl_msgs</depend>
  <depend>pgmorl_sim</depend>
  <depend>roscpp</depend>
  <depend>actionlib</depend>
  <test_depend>rostest</test_depend>
</package>
