<launch>
  <!-- One sim_node serving a problem: services /<name>/{info,reset,step,rollout,evaluate,close}. -->
  <arg name="problem" default="MO-Hopper-v2"/>
  <arg name="name" default="sim_node"/>
  <arg name="num_threads" default="2"/>
  <arg name="seed" default="0"/>
  <arg name="max_envs" default="64"/>
  <arg name="max_steps" default="32768"/>
  <arg name="max_sessions" default="32"/>
  <arg name="max_episodes" default="100"/>
  <arg name="session_idle_timeout" default="600.0"/>
  <arg name="session_reclaim_idle" default="60.0"/>
  <node clear_params="true" pkg="pgmorl_sim" type="sim_node" name="$(arg name)" output="screen" required="true">
    <param name="problem" value="$(arg problem)"/>
    <param name="num_threads" value="$(arg num_threads)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="max_envs" value="$(arg max_envs)"/>
    <param name="max_steps" value="$(arg max_steps)"/>
    <param name="max_sessions" value="$(arg max_sessions)"/>
    <param name="max_episodes" value="$(arg max_episodes)"/>
    <param name="session_idle_timeout" value="$(arg session_idle_timeout)"/>
    <param name="session_reclaim_idle" value="$(arg session_reclaim_idle)"/>
  </node>
</launch>
