<launch><include file="$(dirname)/run.launch" pass_all_args="true"><arg name="problem" value="walker2d_v2"/></include></launch>
