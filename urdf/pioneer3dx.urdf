<?xml version="1.0"?>
<!--
  Pioneer 3-DX (Adept MobileRobots) with a SICK LMS200 on the top deck and a Point Grey Bumblebee2
  stereo camera on top of the laser. Plain URDF, no xacro (Debian ships none).

  Frames follow REP-105 / REP-120:
    base_link       the root: the drive axle's midpoint, 0.0975 m above the floor (the wheel
                    radius), the centre of rotation of the differential drive;
    base_footprint  straight below base_link on the floor (z = 0 is the ground);
    base_laser      the LMS200's scan plane centre;
    stereo_link     the camera body (x forward, REP-103 body convention);
    stereo_{left,right}_optical_frame  REP-103 optical convention (z forward, x right, y down).

  Dimensions (Pioneer 3-DX operations manual / spec sheet): overall 0.455 m long, 0.381 m wide,
  0.237 m high, 9 kg; drive wheels 0.195 m diameter, 0.0475 m wide, 0.33 m apart (the tinySLAM
  Pioneer data give the same half axle, 0.165 m). SICK LMS200: 0.156 x 0.155 x 0.210 m, 4.5 kg; its
  scan plane is taken at the middle of the front window, 0.15 m above the unit's base. Bumblebee2
  (BB2): 0.157 x 0.036 x 0.0474 m, 0.342 kg, 0.12 m baseline.

  The wheel joints are fixed: the datasets record no wheel joint_states, and a cylinder's rotation
  about its own axis is invisible, so robot_state_publisher publishes the whole tree on /tf_static.
  Inertias are those of the solid box / cylinder / sphere of the link's collision geometry.
-->
<robot name="pioneer3dx">

  <material name="pioneer_red"><color rgba="0.72 0.05 0.05 1.0"/></material>
  <material name="tyre_black"><color rgba="0.08 0.08 0.08 1.0"/></material>
  <material name="sick_blue"><color rgba="0.10 0.25 0.60 1.0"/></material>
  <material name="camera_grey"><color rgba="0.55 0.55 0.55 1.0"/></material>

  <!-- base_link is a pure frame: KDL (robot_state_publisher) cannot give the root link an
       inertia, so the body hangs below it as `chassis`, coincident with base_link. -->
  <link name="base_link"/>

  <joint name="chassis_joint" type="fixed">
    <parent link="base_link"/>
    <child link="chassis"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>

  <!-- REP-120's base_footprint: base_link's projection onto the floor. It hangs below base_link
       (rather than being the root) because the odometry sources and carmen_to_bag publish
       odom->base_link (REP-105); a root above base_link would give base_link two parents. -->
  <link name="base_footprint"/>

  <joint name="base_footprint_joint" type="fixed">
    <parent link="base_link"/>
    <child link="base_footprint"/>
    <origin xyz="0 0 -0.0975" rpy="0 0 0"/>
  </joint>

  <!-- Chassis: 0.28 m wide, between the 0.0475 m tyres on the 0.33 m axle; 0.06 m ground
       clearance up to the 0.237 m top deck. The drive axle sits 0.04 m ahead of the body's
       centre; the caster trails behind. -->
  <link name="chassis">
    <visual>
      <origin xyz="-0.04 0 0.051" rpy="0 0 0"/>
      <geometry><box size="0.455 0.28 0.177"/></geometry>
      <material name="pioneer_red"/>
    </visual>
    <collision>
      <origin xyz="-0.04 0 0.051" rpy="0 0 0"/>
      <geometry><box size="0.455 0.28 0.177"/></geometry>
    </collision>
    <inertial>
      <origin xyz="-0.04 0 0.051" rpy="0 0 0"/>
      <mass value="7.5"/>
      <inertia ixx="0.068581" ixy="0" ixz="0" iyy="0.148971" iyz="0" izz="0.178391"/>
    </inertial>
  </link>

  <!-- Drive wheels: the cylinder's axis (z in URDF geometry) is turned onto the axle (y). -->
  <link name="left_wheel">
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.0975" length="0.0475"/></geometry>
      <material name="tyre_black"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.0975" length="0.0475"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.0012823" ixy="0" ixz="0" iyy="0.0023766" iyz="0" izz="0.0012823"/>
    </inertial>
  </link>

  <joint name="left_wheel_joint" type="fixed">
    <parent link="base_link"/>
    <child link="left_wheel"/>
    <origin xyz="0 0.165 0" rpy="0 0 0"/>
  </joint>

  <link name="right_wheel">
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.0975" length="0.0475"/></geometry>
      <material name="tyre_black"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.0975" length="0.0475"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.0012823" ixy="0" ixz="0" iyy="0.0023766" iyz="0" izz="0.0012823"/>
    </inertial>
  </link>

  <joint name="right_wheel_joint" type="fixed">
    <parent link="base_link"/>
    <child link="right_wheel"/>
    <origin xyz="0 -0.165 0" rpy="0 0 0"/>
  </joint>

  <!-- Rear swivel caster, modelled as a 0.075 m sphere touching the floor. -->
  <link name="caster_wheel">
    <visual>
      <geometry><sphere radius="0.0375"/></geometry>
      <material name="tyre_black"/>
    </visual>
    <collision>
      <geometry><sphere radius="0.0375"/></geometry>
    </collision>
    <inertial>
      <mass value="0.1"/>
      <inertia ixx="0.00005625" ixy="0" ixz="0" iyy="0.00005625" iyz="0" izz="0.00005625"/>
    </inertial>
  </link>

  <joint name="caster_wheel_joint" type="fixed">
    <parent link="base_link"/>
    <child link="caster_wheel"/>
    <origin xyz="-0.2 0 -0.06" rpy="0 0 0"/>
  </joint>

  <!-- SICK LMS200 flush with the front edge of the top deck (x = 0.1875 - 0.078). The frame is
       the scan plane centre; the housing hangs 0.15 m below it and rises 0.06 m above. -->
  <link name="base_laser">
    <visual>
      <origin xyz="0 0 -0.045" rpy="0 0 0"/>
      <geometry><box size="0.156 0.155 0.210"/></geometry>
      <material name="sick_blue"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.045" rpy="0 0 0"/>
      <geometry><box size="0.156 0.155 0.210"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 -0.045" rpy="0 0 0"/>
      <mass value="4.5"/>
      <inertia ixx="0.025547" ixy="0" ixz="0" iyy="0.025664" iyz="0" izz="0.018135"/>
    </inertial>
  </link>

  <joint name="base_laser_joint" type="fixed">
    <parent link="base_link"/>
    <child link="base_laser"/>
    <!-- 0.237 (deck) + 0.15 (scan plane above the LMS base) - 0.0975 (base_link height) -->
    <origin xyz="0.1095 0 0.2895" rpy="0 0 0"/>
  </joint>

  <!-- Bumblebee2 resting on the LMS200 (top at 0.447 m above the floor). -->
  <link name="stereo_link">
    <visual>
      <geometry><box size="0.036 0.157 0.0474"/></geometry>
      <material name="camera_grey"/>
    </visual>
    <collision>
      <geometry><box size="0.036 0.157 0.0474"/></geometry>
    </collision>
    <inertial>
      <mass value="0.342"/>
      <inertia ixx="0.00076653" ixy="0" ixz="0" iyy="0.00010097" iyz="0" izz="0.00073943"/>
    </inertial>
  </link>

  <joint name="stereo_joint" type="fixed">
    <parent link="base_link"/>
    <child link="stereo_link"/>
    <!-- 0.447 + 0.0474 / 2 = 0.4707 m above the floor. -->
    <origin xyz="0.1095 0 0.3732" rpy="0 0 0"/>
  </joint>

  <!-- The optical frames: the left camera 0.06 m to the robot's left, the right one 0.06 m to its
       right, so the right camera sits at x = +0.12 m in the left optical frame (the stereo
       baseline). rpy (-pi/2, 0, -pi/2) maps optical z onto body x, optical x onto body -y and
       optical y onto body -z (REP-103). -->
  <link name="stereo_left_optical_frame"/>

  <joint name="stereo_left_optical_joint" type="fixed">
    <parent link="stereo_link"/>
    <child link="stereo_left_optical_frame"/>
    <origin xyz="0 0.06 0" rpy="-1.5707963267948966 0 -1.5707963267948966"/>
  </joint>

  <link name="stereo_right_optical_frame"/>

  <joint name="stereo_right_optical_joint" type="fixed">
    <parent link="stereo_link"/>
    <child link="stereo_right_optical_frame"/>
    <origin xyz="0 -0.06 0" rpy="-1.5707963267948966 0 -1.5707963267948966"/>
  </joint>

</robot>
