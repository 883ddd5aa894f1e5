<!-- MO-Humanoid-v2 robot (Gym humanoid), written from the reference's robot file (docs/PROBLEMS.md). Body
     inertials are explicit (MuJoCo 2.0 capsule rule = check-table "2.0-rule" columns, in body axes
     about the COM; full double precision from tools/mj20_inertials.cpp); geoms carry only collision. -->
<mujoco model="humanoid">
  <compiler angle="degree" coordinate="local" inertiafromgeom="false"/>
  <option collision="predefined" integrator="RK4" iterations="50" solver="PGS" timestep="0.003"/>
  <default>
    <joint armature="1" damping="1" limited="true"/>
    <geom conaffinity="1" condim="1" contype="1" margin="0.001"/>
    <motor ctrllimited="true" ctrlrange="-0.4 0.4"/>
  </default>
  <worldbody>
    <light cutoff="100" diffuse="1 1 1" dir="-0 0 -1.3" directional="true" exponent="1" pos="0 0 1.3" specular=".1 .1 .1"/>
    <geom name="floor" type="plane" pos="0 0 0" size="100 100 0.125" condim="3" friction="1 0.1 0.1" rgba="0.8 0.9 0.8 1"/>
    <body name="torso" pos="0 0 1.4">
      <camera name="track" mode="trackcom" pos="0 -4 0" xyaxes="1 0 0 0 0 1"/>
      <inertial pos="-0.0024462061155152886 0 0.040362400906002266" mass="8.322078939359361" fullinertia="0.15905579528842298 0.14762510597100828 0.033216463086121625 0 -0.003264580847077099 2.572268138596386e-18"/>
      <joint name="root" type="free" pos="0 0 0" armature="0" damping="0" limited="false"/>
      <geom name="torso1" type="capsule" fromto="0 -0.07 0 0 0.07 0" size="0.07"/>
      <geom name="head" type="sphere" pos="0 0 0.19" size="0.09"/>
      <geom name="uwaist" type="capsule" fromto="-0.01 -0.06 -0.12 -0.01 0.06 -0.12" size="0.06"/>
      <body name="lwaist" pos="-0.01 0 -0.26" quat="1 0 -0.002 0">
        <inertial pos="0 0 0" mass="2.0357520395261854" fullinertia="0.007328707342294267 0.0036643536711471335 0.007328707342294267 0 0 8.136499632154534e-19"/>
        <geom name="lwaist" type="capsule" fromto="0 -0.06 0 0 0.06 0" size="0.06"/>
        <joint name="abdomen_z" type="hinge" axis="0 0 1" pos="0 0 0.065" range="-45 45" stiffness="20" damping="5" armature="0.02"/>
        <joint name="abdomen_y" type="hinge" axis="0 1 0" pos="0 0 0.065" range="-75 30" stiffness="10" damping="5" armature="0.02"/>
        <body name="pelvis" pos="0 0 -0.165" quat="1 0 -0.002 0">
          <inertial pos="-0.02 0 0" mass="5.852787113637784" fullinertia="0.037652930431069744 0.02370378781023302 0.037652930431069744 0 0 3.097331862286606e-18"/>
          <joint name="abdomen_x" type="hinge" axis="1 0 0" pos="0 0 0.1" range="-35 35" stiffness="10" damping="5" armature="0.02"/>
          <geom name="butt" type="capsule" fromto="-0.02 -0.07 0 -0.02 0.07 0" size="0.09"/>
          <body name="right_thigh" pos="0 -0.1 -0.04">
            <inertial pos="0 0.005 -0.17" mass="4.525556257747776" fullinertia="0.06445811749522441 0.0644094466946788 0.00819467206449161 0 0 0.0016548072185509652"/>
            <joint name="right_hip_x" type="hinge" axis="1 0 0" pos="0 0 0" range="-25 5" stiffness="10" damping="5" armature="0.01"/>
            <joint name="right_hip_z" type="hinge" axis="0 0 1" pos="0 0 0" range="-60 35" stiffness="10" damping="5" armature="0.01"/>
            <joint name="right_hip_y" type="hinge" axis="0 1 0" pos="0 0 0" range="-110 20" stiffness="20" damping="5" armature="0.008"/>
            <geom name="right_thigh1" type="capsule" fromto="0 0 0 0 0.01 -0.34" size="0.06"/>
            <body name="right_shin" pos="0 0.01 -0.403">
              <inertial pos="0 0 -0.15" mass="2.6324944224829134" fullinertia="0.028300192539832143 0.028300192539832143 0.003160309554190738 0 0 0"/>
              <joint name="right_knee" type="hinge" axis="0 -1 0" pos="0 0 0.02" range="-160 -2" armature="0.006"/>
              <geom name="right_shin1" type="capsule" fromto="0 0 0 0 0 -0.3" size="0.049"/>
              <body name="right_foot" pos="0 0 -0.45">
                <inertial pos="0 0 0.1" mass="1.7671458676442586" fullinertia="0.003976078202199582 0.003976078202199582 0.003976078202199582 0 0 0"/>
                <geom name="right_foot" type="sphere" pos="0 0 0.1" size="0.075"/>
              </body>
            </body>
          </body>
          <body name="left_thigh" pos="0 0.1 -0.04">
            <inertial pos="0 -0.005 -0.17" mass="4.525556257747776" fullinertia="0.06445811749522441 0.0644094466946788 0.00819467206449161 0 0 -0.0016548072185509652"/>
            <joint name="left_hip_x" type="hinge" axis="-1 0 0" pos="0 0 0" range="-25 5" stiffness="10" damping="5" armature="0.01"/>
            <joint name="left_hip_z" type="hinge" axis="0 0 -1" pos="0 0 0" range="-60 35" stiffness="10" damping="5" armature="0.01"/>
            <joint name="left_hip_y" type="hinge" axis="0 1 0" pos="0 0 0" range="-110 20" stiffness="20" damping="5" armature="0.01"/>
            <geom name="left_thigh1" type="capsule" fromto="0 0 0 0 -0.01 -0.34" size="0.06"/>
            <body name="left_shin" pos="0 -0.01 -0.403">
              <inertial pos="0 0 -0.15" mass="2.6324944224829134" fullinertia="0.028300192539832143 0.028300192539832143 0.003160309554190738 0 0 0"/>
              <joint name="left_knee" type="hinge" axis="0 -1 0" pos="0 0 0.02" range="-160 -2" stiffness="1" armature="0.006"/>
              <geom name="left_shin1" type="capsule" fromto="0 0 0 0 0 -0.3" size="0.049"/>
              <body name="left_foot" pos="0 0 -0.45">
                <inertial pos="0 0 0.1" mass="1.7671458676442586" fullinertia="0.003976078202199582 0.003976078202199582 0.003976078202199582 0 0 0"/>
                <geom name="left_foot" type="sphere" pos="0 0 0.1" size="0.075"/>
              </body>
            </body>
          </body>
        </body>
      </body>
      <body name="right_upper_arm" pos="0 -0.17 0.06">
        <inertial pos="0.07999999999999999 -0.07999999999999999 -0.07999999999999999" mass="1.5940598415616258" fullinertia="0.009756553988711898 0.009756553988711898 0.009756553988711896 0.004240653057731296 0.004240653057731299 -0.004240653057731299"/>
        <joint name="right_shoulder1" type="hinge" axis="2 1 1" pos="0 0 0" range="-85 60" stiffness="1" armature="0.0068"/>
        <joint name="right_shoulder2" type="hinge" axis="0 -1 1" pos="0 0 0" range="-85 60" stiffness="1" armature="0.0051"/>
        <geom name="right_uarm1" type="capsule" fromto="0 0 0 0.16 -0.16 -0.16" size="0.04 0.16"/>
        <body name="right_lower_arm" pos="0.18 -0.18 -0.18">
          <inertial pos="0.11013399247995337 0.11013399247995337 0.11013399247995337" mass="1.1983431305833827" fullinertia="0.008747700723514162 0.008747700723514162 0.008747700723514162 -0.004064568839429195 -0.004064568839429194 -0.004064568839429195"/>
          <joint name="right_elbow" type="hinge" axis="0 -1 1" pos="0 0 0" range="-90 50" stiffness="0" armature="0.0028"/>
          <geom name="right_larm" type="capsule" fromto="0.01 0.01 0.01 0.17 0.17 0.17" size="0.031"/>
          <geom name="right_hand" type="sphere" pos="0.18 0.18 0.18" size="0.04"/>
        </body>
      </body>
      <body name="left_upper_arm" pos="0 0.17 0.06">
        <inertial pos="0.07999999999999999 0.07999999999999999 -0.07999999999999999" mass="1.5940598415616258" fullinertia="0.009756553988711898 0.009756553988711898 0.009756553988711896 -0.004240653057731296 0.004240653057731299 0.004240653057731299"/>
        <joint name="left_shoulder1" type="hinge" axis="2 -1 1" pos="0 0 0" range="-60 85" stiffness="1" armature="0.0068"/>
        <joint name="left_shoulder2" type="hinge" axis="0 1 1" pos="0 0 0" range="-60 85" stiffness="1" armature="0.0051"/>
        <geom name="left_uarm1" type="capsule" fromto="0 0 0 0.16 0.16 -0.16" size="0.04 0.16"/>
        <body name="left_lower_arm" pos="0.18 0.18 -0.18">
          <inertial pos="0.11013399247995337 -0.11013399247995337 0.11013399247995337" mass="1.1983431305833827" fullinertia="0.008747700723514162 0.008747700723514162 0.008747700723514162 0.004064568839429195 -0.004064568839429194 0.004064568839429195"/>
          <joint name="left_elbow" type="hinge" axis="0 -1 -1" pos="0 0 0" range="-90 50" stiffness="0" armature="0.0028"/>
          <geom name="left_larm" type="capsule" fromto="0.01 -0.01 0.01 0.17 -0.17 0.17" size="0.031"/>
          <geom name="left_hand" type="sphere" pos="0.18 -0.18 0.18" size="0.04"/>
        </body>
      </body>
    </body>
  </worldbody>
  <!-- BEGIN contact pairs generated by pgmorl_sim_contact_pairs: the 126 geom pairs of MuJoCo's dynamic collision filter,
       with its mixed contact parameters and in its order, so collision="predefined" skips the broad phase -->
  <contact>
    <pair geom1="floor" geom2="head" condim="3" friction="1 1 0.1 0.1 0.1" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="floor" geom2="torso1" condim="3" friction="1 1 0.1 0.1 0.1" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="floor" geom2="uwaist" condim="3" friction="1 1 0.1 0.1 0.1" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="floor" geom2="lwaist" condim="3" friction="1 1 0.1 0.1 0.1" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="floor" geom2="butt" condim="3" friction="1 1 0.1 0.1 0.1" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="floor" geom2="right_thigh1" condim="3" friction="1 1 0.1 0.1 0.1" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="floor" geom2="right_shin1" condim="3" friction="1 1 0.1 0.1 0.1" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="floor" geom2="right_foot" condim="3" friction="1 1 0.1 0.1 0.1" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="floor" geom2="left_thigh1" condim="3" friction="1 1 0.1 0.1 0.1" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="floor" geom2="left_shin1" condim="3" friction="1 1 0.1 0.1 0.1" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="floor" geom2="left_foot" condim="3" friction="1 1 0.1 0.1 0.1" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="floor" geom2="right_uarm1" condim="3" friction="1 1 0.1 0.1 0.1" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="floor" geom2="right_larm" condim="3" friction="1 1 0.1 0.1 0.1" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="floor" geom2="right_hand" condim="3" friction="1 1 0.1 0.1 0.1" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="floor" geom2="left_uarm1" condim="3" friction="1 1 0.1 0.1 0.1" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="floor" geom2="left_larm" condim="3" friction="1 1 0.1 0.1 0.1" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="floor" geom2="left_hand" condim="3" friction="1 1 0.1 0.1 0.1" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="uwaist" geom2="butt" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="head" geom2="butt" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="torso1" geom2="butt" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="torso1" geom2="right_thigh1" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="head" geom2="right_thigh1" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="uwaist" geom2="right_thigh1" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="torso1" geom2="right_shin1" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="head" geom2="right_shin1" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="uwaist" geom2="right_shin1" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="torso1" geom2="right_foot" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="head" geom2="right_foot" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="uwaist" geom2="right_foot" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="torso1" geom2="left_thigh1" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="head" geom2="left_thigh1" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="uwaist" geom2="left_thigh1" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="uwaist" geom2="left_shin1" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="head" geom2="left_shin1" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="torso1" geom2="left_shin1" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="torso1" geom2="left_foot" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="head" geom2="left_foot" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="uwaist" geom2="left_foot" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="torso1" geom2="right_larm" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="torso1" geom2="right_hand" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="head" geom2="right_larm" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="head" geom2="right_hand" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="uwaist" geom2="right_larm" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="uwaist" geom2="right_hand" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="uwaist" geom2="left_larm" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="head" geom2="left_hand" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="uwaist" geom2="left_hand" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="head" geom2="left_larm" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="torso1" geom2="left_hand" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="torso1" geom2="left_larm" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="lwaist" geom2="right_thigh1" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="lwaist" geom2="right_shin1" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="lwaist" geom2="right_foot" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="lwaist" geom2="left_thigh1" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="lwaist" geom2="left_shin1" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="lwaist" geom2="left_foot" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="lwaist" geom2="right_uarm1" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="lwaist" geom2="right_larm" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="lwaist" geom2="right_hand" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="lwaist" geom2="left_uarm1" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="lwaist" geom2="left_larm" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="lwaist" geom2="left_hand" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="butt" geom2="right_shin1" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="butt" geom2="right_foot" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="butt" geom2="left_shin1" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="butt" geom2="left_foot" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="butt" geom2="right_uarm1" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="butt" geom2="right_larm" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="butt" geom2="right_hand" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="butt" geom2="left_uarm1" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="butt" geom2="left_larm" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="butt" geom2="left_hand" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="right_thigh1" geom2="left_thigh1" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="right_thigh1" geom2="left_shin1" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="right_thigh1" geom2="left_foot" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="right_thigh1" geom2="right_uarm1" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="right_thigh1" geom2="right_larm" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="right_thigh1" geom2="right_hand" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="right_thigh1" geom2="left_uarm1" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="right_thigh1" geom2="left_hand" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="right_thigh1" geom2="left_larm" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="right_shin1" geom2="left_thigh1" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="right_shin1" geom2="left_shin1" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="right_shin1" geom2="left_foot" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="right_shin1" geom2="right_uarm1" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="right_shin1" geom2="right_larm" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="right_shin1" geom2="right_hand" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="right_shin1" geom2="left_uarm1" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="right_shin1" geom2="left_larm" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="right_shin1" geom2="left_hand" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="right_foot" geom2="left_thigh1" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="right_foot" geom2="left_shin1" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="right_foot" geom2="left_foot" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="right_foot" geom2="right_uarm1" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="right_foot" geom2="right_hand" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="right_foot" geom2="right_larm" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="right_foot" geom2="left_uarm1" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="right_foot" geom2="left_larm" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="right_foot" geom2="left_hand" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="left_thigh1" geom2="right_uarm1" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="left_thigh1" geom2="right_larm" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="left_thigh1" geom2="right_hand" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="left_thigh1" geom2="left_uarm1" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="left_thigh1" geom2="left_larm" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="left_thigh1" geom2="left_hand" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="left_shin1" geom2="right_uarm1" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="left_shin1" geom2="right_larm" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="left_shin1" geom2="right_hand" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="left_shin1" geom2="left_uarm1" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="left_shin1" geom2="left_hand" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="left_shin1" geom2="left_larm" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="left_foot" geom2="right_uarm1" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="left_foot" geom2="right_larm" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="left_foot" geom2="right_hand" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="left_foot" geom2="left_uarm1" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="left_foot" geom2="left_larm" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="left_foot" geom2="left_hand" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="right_uarm1" geom2="left_uarm1" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="right_uarm1" geom2="left_larm" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="right_uarm1" geom2="left_hand" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="right_larm" geom2="left_uarm1" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="right_hand" geom2="left_uarm1" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="right_larm" geom2="left_larm" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="right_larm" geom2="left_hand" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="right_hand" geom2="left_larm" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
    <pair geom1="right_hand" geom2="left_hand" condim="1" friction="1 1 0.005 1e-04 1e-04" solref="0.02 1" solimp="0.9 0.95 0.001 0.5 2" margin="0.001" gap="0"/>
  </contact>
  <!-- END contact pairs -->
  <tendon>
    <fixed name="left_hipknee">
      <joint coef="-1" joint="left_hip_y"/>
      <joint coef="1" joint="left_knee"/>
    </fixed>
    <fixed name="right_hipknee">
      <joint coef="-1" joint="right_hip_y"/>
      <joint coef="1" joint="right_knee"/>
    </fixed>
  </tendon>
  <actuator>
    <motor name="abdomen_y" joint="abdomen_y" gear="100"/>
    <motor name="abdomen_z" joint="abdomen_z" gear="100"/>
    <motor name="abdomen_x" joint="abdomen_x" gear="100"/>
    <motor name="right_hip_x" joint="right_hip_x" gear="100"/>
    <motor name="right_hip_z" joint="right_hip_z" gear="100"/>
    <motor name="right_hip_y" joint="right_hip_y" gear="300"/>
    <motor name="right_knee" joint="right_knee" gear="200"/>
    <motor name="left_hip_x" joint="left_hip_x" gear="100"/>
    <motor name="left_hip_z" joint="left_hip_z" gear="100"/>
    <motor name="left_hip_y" joint="left_hip_y" gear="300"/>
    <motor name="left_knee" joint="left_knee" gear="200"/>
    <motor name="right_shoulder1" joint="right_shoulder1" gear="25"/>
    <motor name="right_shoulder2" joint="right_shoulder2" gear="25"/>
    <motor name="right_elbow" joint="right_elbow" gear="25"/>
    <motor name="left_shoulder1" joint="left_shoulder1" gear="25"/>
    <motor name="left_shoulder2" joint="left_shoulder2" gear="25"/>
    <motor name="left_elbow" joint="left_elbow" gear="25"/>
  </actuator>
</mujoco>
