<launch>
  <!-- Service-vs-in-process rollout benchmark: a sim_node plus the benchmark client (prints the ratio). -->
  <arg name="problem" default="MO-Hopper-v2"/>
  <arg name="num_threads" default="2"/>
  <arg name="envs" default="4"/>
  <arg name="steps" default="2048"/>
  <arg name="reps" default="7"/>
  <node clear_params="true" pkg="pgmorl_sim" type="sim_node" name="sim_node" output="screen">
    <param name="problem" value="$(arg problem)"/>
    <param name="num_threads" value="$(arg num_threads)"/>
  </node>
  <node clear_params="true" pkg="pgmorl_sim" type="bench_sim_service" name="bench_sim_service" output="screen" required="true"
        args="--problem $(arg problem) --envs $(arg envs) --steps $(arg steps) --reps $(arg reps)"/>
</launch>
