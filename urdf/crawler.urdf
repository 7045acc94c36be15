<?xml version="1.0"?>
<!--
  A tracked search-and-rescue crawler: 0.6 m long, 0.45 m wide over the tracks, with a Hokuyo
  URG-04LX on a mast (scan plane 0.35 m above the floor, clear of rubble a little lower than the
  body) and a Bumblebee2 stereo camera on the front of the deck below it. Plain URDF, no xacro.

  Frames follow REP-105 / REP-120:
    base_link       the root: the centre of the track sprockets, 0.085 m above the floor (the
                    sprocket radius), the skid-steer's centre of rotation;
    base_footprint  straight below base_link on the floor (z = 0 is the ground);
    base_laser      the URG-04LX's scan plane centre;
    stereo_link     the camera body (x forward, REP-103 body convention);
    stereo_{left,right}_optical_frame  REP-103 optical convention (z forward, x right, y down).

  Tracks: 0.6 m long (0.43 m straight run between two 0.17 m sprockets), 0.075 m wide, centred
  0.1875 m either side, so 0.45 m over both. Hull: 0.52 x 0.29 x 0.14 m, 0.05 m ground clearance.
  URG-04LX: 0.05 x 0.05 x 0.07 m, 0.16 kg, scan plane taken 0.045 m above its base (the middle of
  its window). Bumblebee2 (BB2): 0.157 x 0.036 x 0.0474 m, 0.342 kg, 0.12 m baseline.

  Tracks are fixed links: the skid-steer's motion is the base's, not a joint's. Inertias are those
  of the solid box of each link's bounding geometry.
-->
<robot name="crawler">

  <material name="hull_orange"><color rgba="0.90 0.45 0.05 1.0"/></material>
  <material name="track_black"><color rgba="0.08 0.08 0.08 1.0"/></material>
  <material name="mast_grey"><color rgba="0.40 0.40 0.42 1.0"/></material>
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
    <origin xyz="0 0 -0.085" rpy="0 0 0"/>
  </joint>

  <!-- Hull from 0.05 m to 0.19 m above the floor, plus the laser mast (0.015 m radius) from the
       deck up to the URG's base at 0.35 - 0.045 = 0.305 m. -->
  <link name="chassis">
    <visual>
      <origin xyz="0 0 0.035" rpy="0 0 0"/>
      <geometry><box size="0.52 0.29 0.14"/></geometry>
      <material name="hull_orange"/>
    </visual>
    <visual>
      <origin xyz="0.2 0 0.1625" rpy="0 0 0"/>
      <geometry><cylinder radius="0.015" length="0.115"/></geometry>
      <material name="mast_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.035" rpy="0 0 0"/>
      <geometry><box size="0.52 0.29 0.14"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.2 0 0.1625" rpy="0 0 0"/>
      <geometry><cylinder radius="0.015" length="0.115"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0.035" rpy="0 0 0"/>
      <mass value="18.0"/>
      <inertia ixx="0.15555" ixy="0" ixz="0" iyy="0.435" iyz="0" izz="0.53175"/>
    </inertial>
  </link>

  <!-- A track: the straight run as a box, the sprockets at either end as cylinders whose axis
       (z in URDF geometry) is turned onto y. Its lowest points touch the floor. -->
  <link name="left_track">
    <visual>
      <geometry><box size="0.43 0.075 0.17"/></geometry>
      <material name="track_black"/>
    </visual>
    <visual>
      <origin xyz="0.215 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.085" length="0.075"/></geometry>
      <material name="track_black"/>
    </visual>
    <visual>
      <origin xyz="-0.215 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.085" length="0.075"/></geometry>
      <material name="track_black"/>
    </visual>
    <collision>
      <geometry><box size="0.43 0.075 0.17"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.215 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.085" length="0.075"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.215 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.085" length="0.075"/></geometry>
    </collision>
    <inertial>
      <mass value="2.5"/>
      <inertia ixx="0.0071927" ixy="0" ixz="0" iyy="0.081021" iyz="0" izz="0.076172"/>
    </inertial>
  </link>

  <joint name="left_track_joint" type="fixed">
    <parent link="base_link"/>
    <child link="left_track"/>
    <origin xyz="0 0.1875 0" rpy="0 0 0"/>
  </joint>

  <link name="right_track">
    <visual>
      <geometry><box size="0.43 0.075 0.17"/></geometry>
      <material name="track_black"/>
    </visual>
    <visual>
      <origin xyz="0.215 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.085" length="0.075"/></geometry>
      <material name="track_black"/>
    </visual>
    <visual>
      <origin xyz="-0.215 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.085" length="0.075"/></geometry>
      <material name="track_black"/>
    </visual>
    <collision>
      <geometry><box size="0.43 0.075 0.17"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.215 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.085" length="0.075"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.215 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.085" length="0.075"/></geometry>
    </collision>
    <inertial>
      <mass value="2.5"/>
      <inertia ixx="0.0071927" ixy="0" ixz="0" iyy="0.081021" iyz="0" izz="0.076172"/>
    </inertial>
  </link>

  <joint name="right_track_joint" type="fixed">
    <parent link="base_link"/>
    <child link="right_track"/>
    <origin xyz="0 -0.1875 0" rpy="0 0 0"/>
  </joint>

  <!-- URG-04LX on the mast. The frame is the scan plane centre; the housing reaches 0.045 m below
       it and 0.025 m above. -->
  <link name="base_laser">
    <visual>
      <origin xyz="0 0 -0.01" rpy="0 0 0"/>
      <geometry><box size="0.05 0.05 0.07"/></geometry>
      <material name="track_black"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.01" rpy="0 0 0"/>
      <geometry><box size="0.05 0.05 0.07"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 -0.01" rpy="0 0 0"/>
      <mass value="0.16"/>
      <inertia ixx="0.000098667" ixy="0" ixz="0" iyy="0.000098667" iyz="0" izz="0.000066667"/>
    </inertial>
  </link>

  <joint name="base_laser_joint" type="fixed">
    <parent link="base_link"/>
    <child link="base_laser"/>
    <!-- 0.35 m above the floor: 0.35 - 0.085 (base_link height). -->
    <origin xyz="0.2 0 0.265" rpy="0 0 0"/>
  </joint>

  <!-- Bumblebee2 on the deck (0.19 m), its face flush with the hull's front (x = 0.26). -->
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
    <!-- 0.19 + 0.0474 / 2 - 0.085 = 0.1287 -->
    <origin xyz="0.242 0 0.1287" rpy="0 0 0"/>
  </joint>

  <!-- Optical frames as on the Pioneer: rpy (-pi/2, 0, -pi/2) takes optical z onto body x,
       optical x onto body -y, optical y onto body -z (REP-103); 0.12 m baseline. -->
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
