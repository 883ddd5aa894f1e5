<launch>
  <!-- learner_node via sim_node vs learner_node in process (both 2 stepping threads), and the benchmark client. -->
  <arg name="problem" default="MO-Hopper-v2"/>
  <arg name="iterations" default="3"/>
  <arg name="reps" default="2"/>
  <node clear_params="true" pkg="pgmorl_sim" type="sim_node" name="sim_node" output="screen">
    <param name="problem" value="$(arg problem)"/>
    <param name="num_threads" value="2"/>
  </node>
  <node clear_params="true" pkg="pgmorl_learner" type="learner_node" name="learner_node" output="screen">
    <param name="problem" value="$(arg problem)"/>
    <param name="in_process" value="false"/>
  </node>
  <node clear_params="true" pkg="pgmorl_learner" type="learner_node" name="learner_inproc" output="screen">
    <param name="problem" value="$(arg problem)"/>
    <param name="in_process" value="true"/>
    <param name="num_threads" value="2"/>
  </node>
  <node clear_params="true" pkg="pgmorl_learner" type="bench_learner_node" name="bench_learner_node" output="screen" required="true"
        args="--problem $(arg problem) --iterations $(arg iterations) --reps $(arg reps)"/>
</launch>
