<!-- MO-Hopper-v2 / MO-Hopper-v3 robot (PGMORL's modified Gym hopper), written from
     ../shared/spec/models.md §2 and §7. The reference file uses global coordinates; this file
     uses local coordinates (every position converted to its parent frame; same kinematics,
     qpos0 = 0 1.25 0 0 0 0). Body inertials are explicit, computed with the MuJoCo 2.0 capsule
     rule (models.md §0.1, check-table "2.0-rule" columns; full double precision from
     tools/mj20_inertials.cpp); geoms carry only collision. -->
<mujoco model="hopper">
  <compiler angle="degree" coordinate="local" inertiafromgeom="false"/>
  <option integrator="RK4" timestep="0.002"/>
  <default>
    <joint armature="1" damping="40" limited="false"/>
    <geom conaffinity="1" condim="1" contype="1" margin="0.001" solimp="0.8 0.8 0.01" solref="0.02 1"/>
    <motor ctrllimited="true" ctrlrange="-0.4 0.4"/>
  </default>
  <worldbody>
    <light cutoff="100" diffuse="1 1 1" dir="0 0 -1.3" directional="true" exponent="1" pos="0 0 1.3" specular=".1 .1 .1"/>
    <geom name="floor" type="plane" pos="0 0 0" size="80 80 80" condim="3" conaffinity="1" rgba="0.8 0.9 0.8 1"/>
    <body name="torso" pos="0 0 1.25">
      <camera name="track" mode="trackcom" pos="0 -3 -0.25" xyaxes="1 0 0 0 0 1"/>
      <inertial pos="0 0 0" mass="3.5342917352885177" fullinertia="0.06185010536754906 0.06185010536754906 0.004417864669110648 0 0 0"/>
      <joint name="rootx" type="slide" axis="1 0 0" pos="0 0 0" armature="0" damping="0" stiffness="0" limited="false"/>
      <joint name="rootz" type="slide" axis="0 0 1" pos="0 0 0" ref="1.25" armature="0" damping="0" stiffness="0" limited="false"/>
      <joint name="rooty" type="hinge" axis="0 1 0" pos="0 0 0" armature="0" damping="0" stiffness="0" limited="false"/>
      <geom name="torso_geom" type="capsule" fromto="0 0 0.2 0 0 -0.2" size="0.05" friction="0.9 0.005 0.0001"/>
      <body name="thigh" pos="0 0 -0.2">
        <inertial pos="0 0 -0.225" mass="3.926990816987242" fullinertia="0.08426667794785124 0.08426667794785124 0.004908738521234053 0 0 0"/>
        <joint name="thigh_joint" type="hinge" axis="0 -1 0" pos="0 0 0"/>
        <geom name="thigh_geom" type="capsule" fromto="0 0 0 0 0 -0.45" size="0.05" friction="0.9 0.005 0.0001"/>
        <body name="leg" pos="0 0 -0.7">
          <inertial pos="0 0 0" mass="2.7143360527015816" fullinertia="0.06704410050172908 0.06704410050172908 0.0021714688421612654 0 0 0"/>
          <joint name="leg_joint" type="hinge" axis="0 -1 0" pos="0 0 0.25"/>
          <geom name="leg_geom" type="capsule" fromto="0 0 0.25 0 0 -0.25" size="0.04" friction="0.9 0.005 0.0001"/>
          <body name="foot" pos="0.065 0 -0.25">
            <inertial pos="0 0 0" mass="5.0893800988154645" fullinertia="0.009160884177867834 0.0904637312564449 0.0904637312564449 0 1.805285855884288e-17 0"/>
            <joint name="foot_joint" type="hinge" axis="0 -1 0" pos="-0.065 0 0"/>
            <geom name="foot_geom" type="capsule" fromto="-0.195 0 0 0.195 0 0" size="0.06" friction="2 0.005 0.0001"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor joint="thigh_joint" gear="200" ctrllimited="true" ctrlrange="-2 2"/>
    <motor joint="leg_joint" gear="200" ctrllimited="true" ctrlrange="-2 2"/>
    <motor joint="foot_joint" gear="300" ctrllimited="true" ctrlrange="-4 4"/>
  </actuator>
</mujoco>
