<launch><include file="$(dirname)/run.launch" pass_all_args="true"><arg name="problem" value="hopper_v3"/></include></launch>
