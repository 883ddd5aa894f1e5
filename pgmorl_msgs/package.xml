<?xml version="1.0"?>
<package format="2">
  <name>pgmorl_msgs</name>
  <version>0.1.0</version>
  <description>Messages, services and actions of the pgmorl graph.</description>
  <maintainer email="dev@example.com">pgmorl developers</maintainer>
  <license>MIT</license>
  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>
  <depend>std_msgs</depend>
  <depend>actionlib_msgs</depend>
</package>
