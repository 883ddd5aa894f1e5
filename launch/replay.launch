<launch>
  <!-- Replays a recorded run: rosbag play republishes /pgmorl/pareto_front (and the other recorded
       topics), front_markers turns each front into RViz markers, RViz opens with rviz:=true.
       roslaunch pgmorl replay.launch bag:=/path/run.bag [rviz:=true] [rate:=1.0] [scale:=0.001]
       An unindexed bag (x.bag.active after a crash): first `rosbag reindex x.bag.active`, or run
       scripts/pgmorl_plot_bag.py on it, which reindexes it. -->
  <arg name="bag" doc="bag file recorded by the evolution node"/>
  <arg name="rviz" default="false" doc="true: start RViz with config/pgmorl_front.rviz (needs rviz and a display)"/>
  <arg name="rate" default="1.0" doc="rosbag play rate multiplier"/>
  <arg name="delay" default="1.0" doc="seconds rosbag play waits after advertising"/>
  <arg name="wait_for_subscribers" default="false"
       doc="true: play only once every recorded topic has a subscriber (bags of /pgmorl/pareto_front alone)"/>
  <arg name="scale" default="0.001" doc="marker metres per objective unit"/>
  <arg name="frame_id" default="pgmorl_front" doc="frame of the markers (RViz fixed frame)"/>

  <node clear_params="true" pkg="pgmorl" type="front_markers" name="front_markers" output="screen">
    <param name="scale" value="$(arg scale)"/>
    <param name="frame_id" value="$(arg frame_id)"/>
  </node>
  <node clear_params="true" pkg="rosbag" type="play" name="play" output="screen"
        args="$(eval '-q -d %s -r %s %s%s' % (delay, rate, '--wait-for-subscribers ' if wait_for_subscribers else '', bag))"/>
  <node clear_params="true" if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find pgmorl)/config/pgmorl_front.rviz"/>
</launch>
