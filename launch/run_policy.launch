<launch>
  <!-- Runs one archived policy in sim_node and prints its objectives per episode, then exits.
       roslaunch pgmorl run_policy.launch problem:=MO-Hopper-v3 policy:=FILE
       (FILE e.g. from: pgmorl_pick OUTPUT_DIR, option weight 0.6,0.3,0.1, option path-only)
       [episodes:=3] [seed:=0] [in_process:=false] -->
  <arg name="problem" doc="registry name, e.g. MO-Hopper-v3"/>
  <arg name="policy" doc="PolicyState file, e.g. OUTPUT_DIR/policies/12.policy"/>
  <arg name="episodes" default="3"/>
  <arg name="seed" default="0" doc="episode k is reset with seed + k"/>
  <arg name="in_process" default="false" doc="true: evaluate inside run_policy (no sim_node)"/>
  <include unless="$(arg in_process)" file="$(find pgmorl_sim)/launch/sim.launch">
    <arg name="problem" value="$(arg problem)"/>
    <arg name="num_threads" value="1"/>
  </include>
  <node clear_params="true" pkg="pgmorl_sim" type="run_policy" name="run_policy" output="screen" required="true">
    <param name="problem" value="$(arg problem)"/>
    <param name="policy" value="$(arg policy)"/>
    <param name="episodes" value="$(arg episodes)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="in_process" value="$(arg in_process)"/>
    <param name="sim_node" value="/sim_node"/>
  </node>
</launch>
