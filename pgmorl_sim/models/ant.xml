<!-- MO-Ant-v2 robot, written from the reference's robot file (docs/PROBLEMS.md). Body inertials are explicit
     (MuJoCo 2.0 capsule rule, check-table "2.0-rule" columns; full double precision from
     tools/mj20_inertials.cpp); geoms carry only collision.
     The unused custom numeric "init_qpos" of the reference file is omitted (nothing reads it). -->
<mujoco model="ant">
  <compiler angle="degree" coordinate="local" inertiafromgeom="false"/>
  <option collision="predefined" integrator="RK4" timestep="0.01"/>
  <default>
    <joint armature="1" damping="1" limited="true"/>
    <geom conaffinity="0" condim="3" density="5.0" friction="1 0.5 0.5" margin="0.01"/>
  </default>
  <worldbody>
    <light cutoff="100" diffuse="1 1 1" dir="-0 0 -1.3" directional="true" exponent="1" pos="0 0 1.3" specular=".1 .1 .1"/>
    <geom name="floor" type="plane" pos="0 0 0" size="300 300 300" condim="3" conaffinity="1" rgba="0.8 0.9 0.8 1"/>
    <body name="torso" pos="0 0 0.75">
      <camera name="track" mode="trackcom" pos="0 -3 0.3" xyaxes="1 0 0 0 0 1"/>
      <inertial pos="0 0 0" mass="0.3272492347489368" fullinertia="0.00818123086872342 0.00818123086872342 0.00818123086872342 0 0 0"/>
      <geom name="torso_geom" type="sphere" pos="0 0 0" size="0.25"/>
      <joint name="root" type="free" pos="0 0 0" armature="0" damping="0" limited="false" margin="0.01"/>
      <body name="front_left_leg" pos="0 0 0">
        <inertial pos="0.1 0.1 0" mass="0.03647692799740342" fullinertia="0.0002876431230346004 0.0002876431230346004 0.00045856007647750976 -0.00017091695344290938 1.7941510381789742e-20 1.7941510381789742e-20"/>
        <geom name="aux_1_geom" type="capsule" fromto="0 0 0 0.2 0.2 0" size="0.08"/>
        <body name="aux_1" pos="0.2 0.2 0">
          <inertial pos="0.1 0.1 0" mass="0.03647692799740342" fullinertia="0.0002876431230346004 0.0002876431230346004 0.00045856007647750976 -0.00017091695344290938 1.7941510381789742e-20 1.7941510381789742e-20"/>
          <joint name="hip_1" type="hinge" axis="0 0 1" pos="0 0 0" range="-30 30"/>
          <geom name="left_leg_geom" type="capsule" fromto="0 0 0 0.2 0.2 0" size="0.08"/>
          <body pos="0.2 0.2 0">
            <inertial pos="0.2 0.2 0" mass="0.06491137880161697" fullinertia="0.0012833782001687632 0.0012833782001687632 0.002359039988172352 -0.0010756617880035887 2.0053373588283134e-19 2.0053373588283134e-19"/>
            <joint name="ankle_1" type="hinge" axis="-1 1 0" pos="0 0 0" range="30 70"/>
            <geom name="left_ankle_geom" type="capsule" fromto="0 0 0 0.4 0.4 0" size="0.08"/>
          </body>
        </body>
      </body>
      <body name="front_right_leg" pos="0 0 0">
        <inertial pos="-0.1 0.1 0" mass="0.03647692799740342" fullinertia="0.0002876431230346004 0.0002876431230346004 0.00045856007647750976 0.00017091695344290938 -1.7941510381789742e-20 1.7941510381789742e-20"/>
        <geom name="aux_2_geom" type="capsule" fromto="0 0 0 -0.2 0.2 0" size="0.08"/>
        <body name="aux_2" pos="-0.2 0.2 0">
          <inertial pos="-0.1 0.1 0" mass="0.03647692799740342" fullinertia="0.0002876431230346004 0.0002876431230346004 0.00045856007647750976 0.00017091695344290938 -1.7941510381789742e-20 1.7941510381789742e-20"/>
          <joint name="hip_2" type="hinge" axis="0 0 1" pos="0 0 0" range="-30 30"/>
          <geom name="right_leg_geom" type="capsule" fromto="0 0 0 -0.2 0.2 0" size="0.08"/>
          <body pos="-0.2 0.2 0">
            <inertial pos="-0.2 0.2 0" mass="0.06491137880161697" fullinertia="0.0012833782001687632 0.0012833782001687632 0.002359039988172352 0.0010756617880035887 -2.0053373588283134e-19 2.0053373588283134e-19"/>
            <joint name="ankle_2" type="hinge" axis="1 1 0" pos="0 0 0" range="-70 -30"/>
            <geom name="right_ankle_geom" type="capsule" fromto="0 0 0 -0.4 0.4 0" size="0.08"/>
          </body>
        </body>
      </body>
      <body name="back_leg" pos="0 0 0">
        <inertial pos="-0.1 -0.1 0" mass="0.03647692799740342" fullinertia="0.0002876431230346004 0.0002876431230346004 0.00045856007647750976 -0.00017091695344290938 -1.7941510381789742e-20 -1.7941510381789742e-20"/>
        <geom name="aux_3_geom" type="capsule" fromto="0 0 0 -0.2 -0.2 0" size="0.08"/>
        <body name="aux_3" pos="-0.2 -0.2 0">
          <inertial pos="-0.1 -0.1 0" mass="0.03647692799740342" fullinertia="0.0002876431230346004 0.0002876431230346004 0.00045856007647750976 -0.00017091695344290938 -1.7941510381789742e-20 -1.7941510381789742e-20"/>
          <joint name="hip_3" type="hinge" axis="0 0 1" pos="0 0 0" range="-30 30"/>
          <geom name="back_leg_geom" type="capsule" fromto="0 0 0 -0.2 -0.2 0" size="0.08"/>
          <body pos="-0.2 -0.2 0">
            <inertial pos="-0.2 -0.2 0" mass="0.06491137880161697" fullinertia="0.0012833782001687632 0.0012833782001687632 0.002359039988172352 -0.0010756617880035887 -2.0053373588283134e-19 -2.0053373588283134e-19"/>
            <joint name="ankle_3" type="hinge" axis="-1 1 0" pos="0 0 0" range="-70 -30"/>
            <geom name="third_ankle_geom" type="capsule" fromto="0 0 0 -0.4 -0.4 0" size="0.08"/>
          </body>
        </body>
      </body>
      <body name="right_back_leg" pos="0 0 0">
        <inertial pos="0.1 -0.1 0" mass="0.03647692799740342" fullinertia="0.0002876431230346004 0.0002876431230346004 0.00045856007647750976 0.00017091695344290938 1.7941510381789742e-20 -1.7941510381789742e-20"/>
        <geom name="aux_4_geom" type="capsule" fromto="0 0 0 0.2 -0.2 0" size="0.08"/>
        <body name="aux_4" pos="0.2 -0.2 0">
          <inertial pos="0.1 -0.1 0" mass="0.03647692799740342" fullinertia="0.0002876431230346004 0.0002876431230346004 0.00045856007647750976 0.00017091695344290938 1.7941510381789742e-20 -1.7941510381789742e-20"/>
          <joint name="hip_4" type="hinge" axis="0 0 1" pos="0 0 0" range="-30 30"/>
          <geom name="rightback_leg_geom" type="capsule" fromto="0 0 0 0.2 -0.2 0" size="0.08"/>
          <body pos="0.2 -0.2 0">
            <inertial pos="0.2 -0.2 0" mass="0.06491137880161697" fullinertia="0.0012833782001687632 0.0012833782001687632 0.002359039988172352 0.0010756617880035887 2.0053373588283134e-19 -2.0053373588283134e-19"/>
            <joint name="ankle_4" type="hinge" axis="1 1 0" pos="0 0 0" range="30 70"/>
            <geom name="fourth_ankle_geom" type="capsule" fromto="0 0 0 0.4 -0.4 0" size="0.08"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <!-- BEGIN contact pairs generated by pgmorl_sim_contact_pairs: the 13 geom pairs of MuJoCo's dynamic collision filter,
       with its mixed contact parameters and in its order, so collision="predefined" skips the broad phase -->
  <contact>
    <pair geom1="floor" geom2="torso_geom" condim="3" friction="1 1 0.5 0.5 0.5" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.01" gap="0"/>
    <pair geom1="floor" geom2="aux_1_geom" condim="3" friction="1 1 0.5 0.5 0.5" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.01" gap="0"/>
    <pair geom1="floor" geom2="left_leg_geom" condim="3" friction="1 1 0.5 0.5 0.5" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.01" gap="0"/>
    <pair geom1="floor" geom2="left_ankle_geom" condim="3" friction="1 1 0.5 0.5 0.5" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.01" gap="0"/>
    <pair geom1="floor" geom2="aux_2_geom" condim="3" friction="1 1 0.5 0.5 0.5" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.01" gap="0"/>
    <pair geom1="floor" geom2="right_leg_geom" condim="3" friction="1 1 0.5 0.5 0.5" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.01" gap="0"/>
    <pair geom1="floor" geom2="right_ankle_geom" condim="3" friction="1 1 0.5 0.5 0.5" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.01" gap="0"/>
    <pair geom1="floor" geom2="aux_3_geom" condim="3" friction="1 1 0.5 0.5 0.5" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.01" gap="0"/>
    <pair geom1="floor" geom2="back_leg_geom" condim="3" friction="1 1 0.5 0.5 0.5" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.01" gap="0"/>
    <pair geom1="floor" geom2="third_ankle_geom" condim="3" friction="1 1 0.5 0.5 0.5" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.01" gap="0"/>
    <pair geom1="floor" geom2="aux_4_geom" condim="3" friction="1 1 0.5 0.5 0.5" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.01" gap="0"/>
    <pair geom1="floor" geom2="rightback_leg_geom" condim="3" friction="1 1 0.5 0.5 0.5" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.01" gap="0"/>
    <pair geom1="floor" geom2="fourth_ankle_geom" condim="3" friction="1 1 0.5 0.5 0.5" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.01" gap="0"/>
  </contact>
  <!-- END contact pairs -->
  <actuator>
    <motor joint="hip_4" gear="100" ctrllimited="true" ctrlrange="-1 1"/>
    <motor joint="ankle_4" gear="100" ctrllimited="true" ctrlrange="-1 1"/>
    <motor joint="hip_1" gear="100" ctrllimited="true" ctrlrange="-1 1"/>
    <motor joint="ankle_1" gear="100" ctrllimited="true" ctrlrange="-1 1"/>
    <motor joint="hip_2" gear="100" ctrllimited="true" ctrlrange="-1 1"/>
    <motor joint="ankle_2" gear="100" ctrllimited="true" ctrlrange="-1 1"/>
    <motor joint="hip_3" gear="100" ctrllimited="true" ctrlrange="-1 1"/>
    <motor joint="ankle_3" gear="100" ctrllimited="true" ctrlrange="-1 1"/>
  </actuator>
</mujoco>
