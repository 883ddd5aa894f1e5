<!-- MO-Swimmer-v2 robot, written from the reference's robot file (docs/PROBLEMS.md). Body inertials are
     explicit (MuJoCo 2.0 capsule rule, check-table "2.0-rule" columns; full double precision from
     tools/mj20_inertials.cpp); they also set the
     inertia boxes of the fluid model (density 4000, viscosity 0.1). Collision = predefined pairs
     and no pairs are defined, so the swimmer has no contacts at all. -->
<mujoco model="swimmer">
  <compiler angle="degree" coordinate="local" inertiafromgeom="false"/>
  <option collision="predefined" density="4000" integrator="RK4" timestep="0.01" viscosity="0.1"/>
  <default>
    <geom conaffinity="1" condim="1" contype="1"/>
    <joint armature="0.1"/>
  </default>
  <worldbody>
    <light cutoff="100" diffuse="1 1 1" dir="0 0 -1.3" directional="true" exponent="1" pos="0 0 1.3" specular=".1 .1 .1"/>
    <geom name="floor" type="plane" pos="0 0 -0.1" size="40 40 0.1" condim="3" conaffinity="1" rgba="0.8 0.9 0.8 1"/>
    <body name="torso" pos="0 0 0">
      <camera name="track" mode="trackcom" pos="0 -3 3" xyaxes="1 0 0 0 1 1"/>
      <inertial pos="1 0 0" mass="34.55751918948773" fullinertia="0.17278759594743864 3.5709436495803994 3.5709436495803994 0 -7.545422184025343e-16 0"/>
      <geom type="capsule" fromto="1.5 0 0 0.5 0 0" size="0.1" density="1000"/>
      <joint name="slider1" type="slide" axis="1 0 0" pos="0 0 0"/>
      <joint name="slider2" type="slide" axis="0 1 0" pos="0 0 0"/>
      <joint name="rot" type="hinge" axis="0 0 1" pos="0 0 0"/>
      <body name="mid" pos="0.5 0 0">
        <inertial pos="-0.5 0 0" mass="34.55751918948773" fullinertia="0.17278759594743864 3.5709436495803994 3.5709436495803994 0 -7.545422184025343e-16 0"/>
        <geom type="capsule" fromto="0 0 0 -1 0 0" size="0.1" density="1000"/>
        <joint name="rot2" type="hinge" axis="0 0 1" pos="0 0 0" limited="true" range="-100 100"/>
        <body name="back" pos="-1 0 0">
          <inertial pos="-0.5 0 0" mass="34.55751918948773" fullinertia="0.17278759594743864 3.5709436495803994 3.5709436495803994 0 -7.545422184025343e-16 0"/>
          <geom type="capsule" fromto="0 0 0 -1 0 0" size="0.1" density="1000"/>
          <joint name="rot3" type="hinge" axis="0 0 1" pos="0 0 0" limited="true" range="-100 100"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor joint="rot2" gear="300" ctrllimited="true" ctrlrange="-1 1"/>
    <motor joint="rot3" gear="300" ctrllimited="true" ctrlrange="-1 1"/>
  </actuator>
</mujoco>
