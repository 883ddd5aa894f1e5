<?xml version="1.0"?>
<package format="2">
  <name>pgmorl_example_problems</name>
  <version>0.1.0</version>
  <description>Two problems that are not in the PGMORL paper, brought to pgmorl the way a user brings a robot: one declared in YAML (mo-halfcheetah-v5), one written in C++ (swimmer-radial-v0).</description>
  <maintainer email="dev@example.com">pgmorl developers</maintainer>
  <license>MIT</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>pgmorl_sim</depend>
  <exec_depend>pgmorl_evolution</exec_depend>
  <test_depend>rostest</test_depend>
  <test_depend>pgmorl_msgs</test_depend>
  <test_depend>std_msgs</test_depend>
  <export>
    <!-- read by the registry of pgmorl_sim; rospack plugins, attribute problems, of pgmorl_sim lists it -->
    <pgmorl_sim problems="${prefix}/problems.yaml"/>
  </export>
</package>
