<launch>
  <!-- One PGMORL run of any problem: roslaunch pgmorl_evolution run.launch problem:=hopper_v3
       [profile:=quick|paper] [algorithm:=pgmorl|ra|pfa|moead|random|pgmorl_plus|meta] [seed:=0] [num_tasks:=N] [num_learners:=2]
       [in_process:=false] [output_dir:=...] [record:=true] [markers:=true] [resume:=false] [overwrite:=false]
       [config:=FILE] [discover:=true]. The per-problem launch files (<problem>.launch) include this one.
       Starts a sim_node per learner (unless in_process), num_learners learner_nodes (0..8),
       evolution_node (meta_node for algorithm:=meta: the META baseline, docs/META.md), front_markers (RViz) and a rosbag record of the /pgmorl topics into
       <output_dir>/front.bag (front_resumed.bag with resume:=true, so the first part's bag is kept).
       With discover (default), learners started later with learners.launch, on this host or another,
       join the run (README, "More machines"); num_learners:=0 leaves all learning to them.
       Everything about the run is in the config file: config:=FILE, or else config/<problem>.yaml of the
       package that declares the problem (evolution_node and meta_node find it through the registry and
       refuse a config of another problem); learners and sim_nodes get `problem` (a registry name or
       file name, which the simulator's registry resolves). -->
  <arg name="problem"/>                            <!-- any registered problem (rosrun pgmorl_sim pgmorl_problems), e.g. hopper_v3 -->
  <arg name="config" default=""/>                  <!-- empty: config/<problem>.yaml of the problem's own package -->
  <arg name="algorithm" default="pgmorl"/>         <!-- pgmorl | ra | pfa | moead | random | pgmorl_plus | meta -->
  <arg name="seed" default="0"/>
  <arg name="num_tasks" default=""/>               <!-- empty: the config's evolution/num_tasks -->
  <arg name="profile" default="quick"/>            <!-- quick | paper (Table 2) -->
  <arg name="output_dir" default="$(env HOME)/pgmorl_runs/$(arg problem)_$(arg profile)/$(arg algorithm)/$(arg seed)"/>
  <arg name="num_learners" default="2"/>           <!-- 0..8; default = the 2 cores of this machine -->
  <arg name="discover" default="true"/>            <!-- learners that the master lists later join the run -->
  <arg name="in_process" default="false"/>         <!-- true: learners simulate in process, no sim_nodes -->
  <arg name="record" default="true"/>
  <arg name="resume" default="false"/>             <!-- true: continue from <output_dir>/checkpoint.bin (same seed/config) -->
  <arg name="overwrite" default="false"/>          <!-- true: start afresh over an earlier run in output_dir -->
  <arg name="resume_other_code" default="false"/>  <!-- true: a resume by another code version than the run's goes on -->
  <arg name="markers" default="true"/>             <!-- publish /pgmorl/pareto_front_markers for RViz (front_markers) -->
  <arg name="meta_settings" default="{}"/>         <!-- algorithm:=meta: META's settings as YAML, e.g. "{meta_batch: 10, fast_batch: 10}" (docs/META.md) -->
  <arg name="wait_subscribers" default="$(eval (1 if record else 0) + (1 if markers else 0))"/>  <!-- front subscribers awaited before training -->

  <!-- Every node of the run talks on the loopback unless the user chose an address (ROS 1 has no
       authentication; README "Network"). ROS_HOSTNAME, if set, takes precedence over ROS_IP. -->
  <env name="ROS_IP" value="$(optenv ROS_IP 127.0.0.1)"/>

  <!-- learner k: action /learner_k/task, rollouts through /sim_k -->
  <group if="$(eval num_learners >= 1)"><include file="$(dirname)/learner_pair.launch.xml"><arg name="k" value="0"/><arg name="problem" value="$(arg problem)"/><arg name="in_process" value="$(arg in_process)"/></include></group>
  <group if="$(eval num_learners >= 2)"><include file="$(dirname)/learner_pair.launch.xml"><arg name="k" value="1"/><arg name="problem" value="$(arg problem)"/><arg name="in_process" value="$(arg in_process)"/></include></group>
  <group if="$(eval num_learners >= 3)"><include file="$(dirname)/learner_pair.launch.xml"><arg name="k" value="2"/><arg name="problem" value="$(arg problem)"/><arg name="in_process" value="$(arg in_process)"/></include></group>
  <group if="$(eval num_learners >= 4)"><include file="$(dirname)/learner_pair.launch.xml"><arg name="k" value="3"/><arg name="problem" value="$(arg problem)"/><arg name="in_process" value="$(arg in_process)"/></include></group>
  <group if="$(eval num_learners >= 5)"><include file="$(dirname)/learner_pair.launch.xml"><arg name="k" value="4"/><arg name="problem" value="$(arg problem)"/><arg name="in_process" value="$(arg in_process)"/></include></group>
  <group if="$(eval num_learners >= 6)"><include file="$(dirname)/learner_pair.launch.xml"><arg name="k" value="5"/><arg name="problem" value="$(arg problem)"/><arg name="in_process" value="$(arg in_process)"/></include></group>
  <group if="$(eval num_learners >= 7)"><include file="$(dirname)/learner_pair.launch.xml"><arg name="k" value="6"/><arg name="problem" value="$(arg problem)"/><arg name="in_process" value="$(arg in_process)"/></include></group>
  <group if="$(eval num_learners >= 8)"><include file="$(dirname)/learner_pair.launch.xml"><arg name="k" value="7"/><arg name="problem" value="$(arg problem)"/><arg name="in_process" value="$(arg in_process)"/></include></group>

  <node clear_params="true" unless="$(eval algorithm == 'meta')" pkg="pgmorl_evolution" type="evolution_node" name="evolution_node" output="screen" required="true">
    <rosparam command="load" file="$(arg config)" if="$(eval config != '')"/>
    <param name="config_file" value="$(arg config)"/>
    <param name="config_problem" value="$(arg problem)"/>
    <param name="algorithm" value="$(arg algorithm)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="num_tasks" value="$(arg num_tasks)" if="$(eval num_tasks != '')"/>
    <param name="profile" value="$(arg profile)"/>
    <param name="output_dir" value="$(arg output_dir)"/>
    <rosparam param="learners" subst_value="true">$(eval str(['/learner_%d/task' % i for i in range(int(num_learners))]))</rosparam>
    <param name="wait_subscribers" value="$(arg wait_subscribers)"/>
    <param name="discover" value="$(arg discover)"/>
    <param name="resume" value="$(arg resume)"/>
    <param name="overwrite" value="$(arg overwrite)"/>
    <param name="resume_other_code" value="$(arg resume_other_code)"/>
  </node>

  <!-- META: the same learners do its meta-batch tasks and adaptations; its budget is the PGMORL
       run's of this config and profile (META's own settings: docs/META.md, as ~parameters) -->
  <node clear_params="true" if="$(eval algorithm == 'meta')" pkg="pgmorl_evolution" type="meta_node" name="meta_node" output="screen" required="true">
    <param name="config_file" value="$(arg config)"/>
    <param name="config_problem" value="$(arg problem)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="num_tasks" value="$(arg num_tasks)" if="$(eval num_tasks != '')"/>
    <param name="profile" value="$(arg profile)"/>
    <param name="output_dir" value="$(arg output_dir)"/>
    <rosparam param="learners" subst_value="true">$(eval str(['/learner_%d/task' % i for i in range(int(num_learners))]))</rosparam>
    <param name="wait_subscribers" value="$(arg wait_subscribers)"/>
    <param name="resume" value="$(arg resume)"/>
    <param name="overwrite" value="$(arg overwrite)"/>
    <rosparam subst_value="true">$(arg meta_settings)</rosparam>
  </node>

  <!-- live RViz view of the front: rviz -d $(find pgmorl)/config/pgmorl_front.rviz -->
  <node clear_params="true" if="$(arg markers)" pkg="pgmorl" type="front_markers" name="front_markers"/>

  <node clear_params="true" if="$(arg record)" pkg="pgmorl_evolution" type="record_front.sh" name="front_recorder"
        args="$(eval output_dir + (' front_resumed.bag' if resume else ' front.bag'))"/>
</launch>
