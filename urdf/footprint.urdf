<?xml version="1.0"?>
<!--
  A robot of unknown build, drawn as its footprint: what replay.launch loads into robot_description
  with robot:=none, for bags that carry their own base_link -> sensor transforms (carmen_to_bag's,
  the demo bag's). rviz's RobotModel then shows where base_link is, and which way it faces, instead of
  an error for a missing description. One link and no joint, so there is nothing for
  robot_state_publisher to publish and none is started: no second publisher of the bag's frames.

  The disc is 0.4 m across (about a Pioneer's or a small crawler's width) and 2 cm thick, on
  base_link's plane; the wedge on it points along base_link's x axis (REP-103: forward). Visual
  geometry only: it is not a collision model and claims no dimensions of the real robot.
-->
<robot name="footprint">
  <material name="footprint_grey"><color rgba="0.6 0.6 0.6 0.5"/></material>
  <material name="heading_orange"><color rgba="1.0 0.55 0.0 0.8"/></material>

  <link name="base_link">
    <visual>
      <geometry><cylinder radius="0.2" length="0.02"/></geometry>
      <material name="footprint_grey"/>
    </visual>
    <visual>
      <origin xyz="0.12 0 0.015" rpy="0 0 0"/>
      <geometry><box size="0.14 0.04 0.01"/></geometry>
      <material name="heading_orange"/>
    </visual>
  </link>
</robot>
