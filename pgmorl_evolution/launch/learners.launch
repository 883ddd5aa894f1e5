<launch>
  <!-- Learners for a running evolution, on this host: roslaunch pgmorl_evolution learners.launch
       problem:=hopper_v3 count:=16 [in_process:=false] [prefix:=NAME].
       Starts `count` learner_nodes, each with its own sim_node (unless in_process), in the namespace
       /<prefix>: /<prefix>/learner_k (action /<prefix>/learner_k/task) rollouts through
       /<prefix>/sim_k. A learner and its sim_node talk on this host; only the Task action's goals,
       feedback and results go to the evolution node. An evolution node started with discover:=true
       (run.launch's default) finds them in the master's registry and hands them tasks at its next
       dispatch; learners that stop leave the run, their tasks go to others.
       The prefix must differ between hosts (ROS 1 shuts down the older of two nodes of one name); the
       default, $(anon learners), holds this host's name and a number of its own.
       Across hosts set ROS_MASTER_URI to the master's and ROS_IP (or ROS_HOSTNAME) to this host's address on
       the private network first (README, "More machines"). -->
  <arg name="problem"/>                         <!-- e.g. hopper_v3 (registry or file name) -->
  <arg name="count" default="1"/>               <!-- learners on this host, >= 1 -->
  <arg name="in_process" default="false"/>      <!-- true: learners simulate in process, no sim_nodes -->
  <arg name="prefix" default="$(anon learners)"/>

  <env name="ROS_IP" value="$(optenv ROS_IP 127.0.0.1)"/>
  <group ns="$(arg prefix)">
    <include file="$(dirname)/learner_chain.launch.xml">
      <arg name="k" value="0"/>
      <arg name="count" value="$(arg count)"/>
      <arg name="problem" value="$(arg problem)"/>
      <arg name="in_process" value="$(arg in_process)"/>
      <arg name="ns" value="/$(arg prefix)"/>
    </include>
  </group>
</launch>
