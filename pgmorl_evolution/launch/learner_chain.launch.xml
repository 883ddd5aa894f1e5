<launch>
  <!-- Learner pairs k..count-1 (learner_pair.launch.xml), one per include of this file: launch files
       have no loops, so the file includes itself for k + 1. -->
  <arg name="k"/>
  <arg name="count"/>
  <arg name="problem"/>
  <arg name="in_process"/>
  <arg name="ns"/>
  <group if="$(eval int(k) &lt; int(count))">
    <include file="$(dirname)/learner_pair.launch.xml">
      <arg name="k" value="$(arg k)"/>
      <arg name="problem" value="$(arg problem)"/>
      <arg name="in_process" value="$(arg in_process)"/>
      <arg name="ns" value="$(arg ns)"/>
    </include>
    <include file="$(dirname)/learner_chain.launch.xml">
      <arg name="k" value="$(eval int(k) + 1)"/>
      <arg name="count" value="$(arg count)"/>
      <arg name="problem" value="$(arg problem)"/>
      <arg name="in_process" value="$(arg in_process)"/>
      <arg name="ns" value="$(arg ns)"/>
    </include>
  </group>
</launch>
