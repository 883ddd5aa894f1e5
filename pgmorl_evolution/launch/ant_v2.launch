<launch>
  <!-- PGMORL on MO-Ant-v2: roslaunch pgmorl_evolution ant_v2.launch [profile:=quick|paper] [algorithm:=pgmorl|ra|pfa|moead|random]
       [seed:=0] [num_tasks:=N] [num_learners:=2] [in_process:=false] [output_dir:=...] [record:=true] [resume:=false] [overwrite:=false] [config:=FILE] -->
  <arg name="config" default="$(find pgmorl)/config/ant_v2.yaml"/>  <!-- problem config (Tables 2-3, profiles) -->
  <arg name="profile" default="quick"/>
  <arg name="algorithm" default="pgmorl"/>
  <arg name="seed" default="0"/>
  <arg name="num_tasks" default=""/>
  <arg name="num_learners" default="2"/>
  <arg name="in_process" default="false"/>
  <arg name="record" default="true"/>
  <arg name="markers" default="true"/>  <!-- front_markers for RViz -->
  <arg name="resume" default="false"/>  <!-- true: continue the stopped run in output_dir from its checkpoint -->
  <arg name="overwrite" default="false"/>  <!-- true: start afresh over an earlier run in output_dir -->
  <arg name="output_dir" default="$(env HOME)/pgmorl_runs/ant_v2_$(arg profile)/$(arg algorithm)/$(arg seed)"/>
  <include file="$(dirname)/pgmorl_run.launch.xml">
    <arg name="config_name" value="ant_v2"/>
    <arg name="config" value="$(arg config)"/>
    <arg name="problem" value="MO-Ant-v2"/>
    <arg name="profile" value="$(arg profile)"/>
    <arg name="algorithm" value="$(arg algorithm)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="num_tasks" value="$(arg num_tasks)"/>
    <arg name="num_learners" value="$(arg num_learners)"/>
    <arg name="in_process" value="$(arg in_process)"/>
    <arg name="record" value="$(arg record)"/>
    <arg name="markers" value="$(arg markers)"/>
    <arg name="resume" value="$(arg resume)"/>
    <arg name="overwrite" value="$(arg overwrite)"/>
    <arg name="output_dir" value="$(arg output_dir)"/>
  </include>
</launch>
