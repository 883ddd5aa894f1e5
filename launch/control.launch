<launch>
  <!-- A finished run's Pareto set driving a robot: robot_sim (the stand-in for a robot's driver, on
       /robot/joint_states, /robot/odom, /robot/extra_observation, /robot/command, /robot/objectives)
       and policy_node (the run's policies as controllers; ~set_preference, ~active, dynamic_reconfigure).
       roslaunch pgmorl control.launch problem:=MO-HalfCheetah-v2 run:=OUTPUT_DIR [weight:=1,0]
         [objectives:=F1,F2] [interpolate:=true] [real_time_factor:=1] [lockstep:=false] [seed:=0]
         [episodes:=0] [robot:=true] [rviz:=true]
       For a real robot, robot:=false starts policy_node alone on the robot's topics. -->
  <arg name="problem" doc="registry name (MO-HalfCheetah-v2) or file name (half_cheetah_v2)"/>
  <arg name="run" doc="the run's output folder (policies/manifest.csv + policy files)"/>
  <arg name="weight" default="" doc="preference w1,w2[,w3]; empty: uniform (unless objectives is given)"/>
  <arg name="objectives" default="" doc="objective target F1,F2[,F3] instead of a weight"/>
  <arg name="interpolate" default="false" doc="a blended policy on the continuous front"/>
  <arg name="real_time_factor" default="1.0" doc="robot_sim: simulated seconds per wall second"/>
  <arg name="lockstep" default="false" doc="robot_sim waits for each command (tests)"/>
  <arg name="seed" default="0" doc="robot_sim: episode k is reset with seed + k"/>
  <arg name="episodes" default="0" doc="robot_sim: stop after this many episodes (0: never)"/>
  <arg name="wait_subscribers" default="0" doc="robot_sim: wait for this many subscribers of episode_objectives (tests)"/>
  <arg name="robot" default="true" doc="false: no robot_sim (a real robot provides the topics)"/>
  <arg name="rviz" default="false" doc="RViz: the robot's geoms and the front with the active point"/>
  <arg name="markers" default="$(arg rviz)" doc="robot_markers (/robot/markers) without RViz"/>
  <node clear_params="true" if="$(arg robot)" pkg="pgmorl_sim" type="robot_sim" name="robot_sim" output="screen" required="true">
    <param name="problem" value="$(arg problem)"/>
    <param name="real_time_factor" value="$(arg real_time_factor)"/>
    <param name="lockstep" value="$(arg lockstep)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="episodes" value="$(arg episodes)"/>
    <param name="wait_subscribers" value="$(arg wait_subscribers)"/>
  </node>
  <node clear_params="true" pkg="pgmorl_evolution" type="policy_node" name="policy_node" output="screen" required="true">
    <param name="problem" value="$(arg problem)"/>
    <param name="run" value="$(arg run)"/>
    <param name="weight" type="str" value="$(arg weight)"/>
    <param name="objectives" type="str" value="$(arg objectives)"/>
    <param name="interpolate" value="$(arg interpolate)"/>
    <!-- robot_sim stamps every part of one instant alike -->
    <param name="match_stamps" value="$(arg robot)"/>
  </node>
  <node clear_params="true" if="$(arg markers)" pkg="pgmorl_sim" type="robot_markers" name="robot_markers">
    <param name="problem" value="$(arg problem)"/>
  </node>
  <!-- rviz is optional (scripts/install_deps.sh with the rviz option) -->
  <node clear_params="true" if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find pgmorl)/config/pgmorl_control.rviz"/>
</launch>
