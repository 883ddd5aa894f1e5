<launch>
  <!-- Learner k (<ns>/learner_k, action <ns>/learner_k/task) and, unless in_process, its sim_node <ns>/sim_k.
       Neither is required: a learner or sim_node that dies is started again by roslaunch (respawn),
       while evolution_node gives the lost task to another learner and the learner reconnects to its
       restarted sim_node, so the run goes on with its full budget. Only evolution_node's death ends it. -->
  <arg name="k"/>
  <arg name="problem"/>
  <arg name="in_process" default="false"/>
  <arg name="ns" default=""/>  <!-- the namespace the pair is started in (a group ns), "" or e.g. /host_a -->
  <node clear_params="true" unless="$(arg in_process)" pkg="pgmorl_sim" type="sim_node" name="sim_$(arg k)" respawn="true" respawn_delay="1">
    <param name="problem" value="$(arg problem)"/>
    <param name="num_threads" value="1"/>
    <!-- one stepping thread while every core is busy; more for a rollout that starts with a core
         free (the last task of a stage, alone), which never changes its trajectory -->
    <param name="adaptive_threads" value="true"/>
  </node>
  <node clear_params="true" pkg="pgmorl_learner" type="learner_node" name="learner_$(arg k)" respawn="true" respawn_delay="1">
    <param name="problem" value="$(arg problem)"/>
    <param name="in_process" value="$(arg in_process)"/>
    <param name="sim_node" value="$(arg ns)/sim_$(arg k)"/>
    <param name="num_threads" value="1"/>
  </node>
</launch>
