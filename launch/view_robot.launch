<?xml version="1.0"?>
<!--
  Shows a robot description on its own, to inspect the URDF and its sensor frames:

    roslaunch sar_slam view_robot.launch [robot:=pioneer3dx|crawler] [rviz:=false]

  robot_state_publisher publishes every frame of urdf/ROBOT.urdf below base_link on /tf_static
  (all joints are fixed); rviz shows them with their names.
-->
<launch>
  <arg name="robot" default="pioneer3dx" doc="pioneer3dx or crawler"/>
  <arg name="rviz" default="true" doc="start rviz with config/view_robot.rviz"/>

  <param name="robot_description" textfile="$(find sar_slam)/urdf/$(arg robot).urdf"/>
  <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher"/>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find sar_slam)/config/view_robot.rviz"/>
</launch>
