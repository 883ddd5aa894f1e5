<!-- MO-Walker2d-v2 robot, written from ../shared/spec/models.md §5 and §7. The reference file uses
     global coordinates; this file uses local coordinates (positions converted to the parent frame;
     qpos0 = 0 1.25 0 0 0 0 0 0 0). Body inertials are explicit (MuJoCo 2.0 capsule rule,
     check-table "2.0-rule" columns; full double precision from
     tools/mj20_inertials.cpp, density 1500); geoms carry only collision. -->
<mujoco model="walker2d">
  <compiler angle="degree" coordinate="local" inertiafromgeom="false"/>
  <option integrator="RK4" timestep="0.002"/>
  <default>
    <joint armature="0.01" damping="3" limited="true"/>
    <geom conaffinity="0" condim="3" contype="1" density="1500" friction="0.7 0.1 0.1"/>
  </default>
  <worldbody>
    <light cutoff="100" diffuse="1 1 1" dir="-0 0 -1.3" directional="true" exponent="1" pos="0 0 1.3" specular=".1 .1 .1"/>
    <geom name="floor" type="plane" pos="0 0 0" size="40 40 40" condim="3" conaffinity="1" rgba="0.8 0.9 0.8 1"/>
    <body name="torso" pos="0 0 1.25">
      <camera name="track" mode="trackcom" pos="0 -3 -0.25" xyaxes="1 0 0 0 0 1"/>
      <inertial pos="0 0 0" mass="5.3014376029327765" fullinertia="0.0927751580513236 0.0927751580513236 0.006626797003665971 0 0 0"/>
      <joint name="rootx" type="slide" axis="1 0 0" pos="0 0 0" armature="0" damping="0" stiffness="0" limited="false"/>
      <joint name="rootz" type="slide" axis="0 0 1" pos="0 0 0" ref="1.25" armature="0" damping="0" stiffness="0" limited="false"/>
      <joint name="rooty" type="hinge" axis="0 1 0" pos="0 0 0" armature="0" damping="0" stiffness="0" limited="false"/>
      <geom name="torso_geom" type="capsule" fromto="0 0 0.2 0 0 -0.2" size="0.05" friction="0.9 0.1 0.1"/>
      <body name="thigh" pos="0 0 -0.2">
        <inertial pos="0 0 -0.225" mass="5.8904862254808625" fullinertia="0.12640001692177685 0.12640001692177685 0.007363107781851079 0 0 0"/>
        <joint name="thigh_joint" type="hinge" axis="0 -1 0" pos="0 0 0" range="-150 0"/>
        <geom name="thigh_geom" type="capsule" fromto="0 0 0 0 0 -0.45" size="0.05" friction="0.9 0.1 0.1"/>
        <body name="leg" pos="0 0 -0.7">
          <inertial pos="0 0 0" mass="4.071504079052373" fullinertia="0.10056615075259362 0.10056615075259362 0.0032572032632418985 0 0 0"/>
          <joint name="leg_joint" type="hinge" axis="0 -1 0" pos="0 0 0.25" range="-150 0"/>
          <geom name="leg_geom" type="capsule" fromto="0 0 0.25 0 0 -0.25" size="0.04" friction="0.9 0.1 0.1"/>
          <body name="foot" pos="0.1 0 -0.25">
            <inertial pos="0 0 0" mass="4.41079608564007" fullinertia="0.007939432954152125 0.028817201092848462 0.028817201092848462 0 4.6357957780732344e-18 0"/>
            <joint name="foot_joint" type="hinge" axis="0 -1 0" pos="-0.1 0 0" range="-45 45"/>
            <geom name="foot_geom" type="capsule" fromto="-0.1 0 0 0.1 0 0" size="0.06" friction="0.9 0.1 0.1"/>
          </body>
        </body>
      </body>
      <body name="thigh_left" pos="0 0 -0.2">
        <inertial pos="0 0 -0.225" mass="5.8904862254808625" fullinertia="0.12640001692177685 0.12640001692177685 0.007363107781851079 0 0 0"/>
        <joint name="thigh_left_joint" type="hinge" axis="0 -1 0" pos="0 0 0" range="-150 0"/>
        <geom name="thigh_left_geom" type="capsule" fromto="0 0 0 0 0 -0.45" size="0.05" friction="0.9 0.1 0.1"/>
        <body name="leg_left" pos="0 0 -0.7">
          <inertial pos="0 0 0" mass="4.071504079052373" fullinertia="0.10056615075259362 0.10056615075259362 0.0032572032632418985 0 0 0"/>
          <joint name="leg_left_joint" type="hinge" axis="0 -1 0" pos="0 0 0.25" range="-150 0"/>
          <geom name="leg_left_geom" type="capsule" fromto="0 0 0.25 0 0 -0.25" size="0.04" friction="0.9 0.1 0.1"/>
          <body name="foot_left" pos="0.1 0 -0.25">
            <inertial pos="0 0 0" mass="4.41079608564007" fullinertia="0.007939432954152125 0.028817201092848462 0.028817201092848462 0 4.6357957780732344e-18 0"/>
            <joint name="foot_left_joint" type="hinge" axis="0 -1 0" pos="-0.1 0 0" range="-45 45"/>
            <geom name="foot_left_geom" type="capsule" fromto="-0.1 0 0 0.1 0 0" size="0.06" friction="1.9 0.1 0.1"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor joint="thigh_joint" gear="100" ctrllimited="true" ctrlrange="-1 1"/>
    <motor joint="leg_joint" gear="100" ctrllimited="true" ctrlrange="-1 1"/>
    <motor joint="foot_joint" gear="100" ctrllimited="true" ctrlrange="-1 1"/>
    <motor joint="thigh_left_joint" gear="100" ctrllimited="true" ctrlrange="-1 1"/>
    <motor joint="leg_left_joint" gear="100" ctrllimited="true" ctrlrange="-1 1"/>
    <motor joint="foot_left_joint" gear="100" ctrllimited="true" ctrlrange="-1 1"/>
  </actuator>
</mujoco>
