<launch>
  <!-- One C++ node under a bare roslaunch (test_loopback): its data (TCPROS) server follows ROS_IP. -->
  <node pkg="pgmorl" type="front_markers" name="front_markers"/>
</launch>
