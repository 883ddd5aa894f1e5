<launch>
  <!-- One learner_node (action /<name>/task), with its own sim_node unless in_process or with_sim:=false. -->
  <arg name="problem" default="MO-Hopper-v2"/>
  <arg name="name" default="learner_node"/>
  <arg name="in_process" default="false"/>
  <arg name="with_sim" default="true"/>
  <arg name="sim_node" default="/sim_node"/>
  <arg name="num_threads" default="1"/>
  <include file="$(find pgmorl_sim)/launch/sim.launch" if="$(eval with_sim and not in_process)">
    <arg name="problem" value="$(arg problem)"/>
  </include>
  <node clear_params="true" pkg="pgmorl_learner" type="learner_node" name="$(arg name)" output="screen" required="true">
    <param name="problem" value="$(arg problem)"/>
    <param name="in_process" value="$(arg in_process)"/>
    <param name="sim_node" value="$(arg sim_node)"/>
    <param name="num_threads" value="$(arg num_threads)"/>
  </node>
</launch>
