<?xml version="1.0"?>
<!--
  The simulated robot in place of the real one: the rest of the suite runs against it unchanged.

    roslaunch sar_slam sim.launch [scene:=office_loop|collapsed_building|large_hall|/abs/scene.yaml]
        [robot:=pioneer3dx|crawler] [laser:=hokuyo_urg04lx|sick_lms200_181|sick_lms200_361]
        [seed:=1] [fast:=false] [realtime_factor:=1] [stereo_rate:=2] [rviz:=false]

  sim_node publishes /clock (every node runs on /use_sim_time), /scan, /odom, tf odom -> base_link,
  /stereo/{left,right}/image_raw/compressed and camera_info, /ground_truth/odom and
  /ground_truth/objects (the truth is never in tf), and follows /cmd_vel. robot_state_publisher
  publishes the sensor frames of urdf/ROBOT.urdf; two image_republisher_node instances decode the
  compressed images onto /stereo/{left,right}/image_raw for rviz and other nodes.
  fast:=true runs the simulation as fast as the CPU allows (realtime_factor 0).
-->
<launch>
  <arg name="scene" default="office_loop" doc="a scene name in config/scenes/ or the absolute path of a scene yaml"/>
  <arg name="robot" default="pioneer3dx" doc="pioneer3dx or crawler"/>
  <arg name="laser" default="hokuyo_urg04lx" doc="hokuyo_urg04lx, sick_lms200_181 or sick_lms200_361"/>
  <arg name="seed" default="1" doc="seed of sensor noise and odometry drift"/>
  <arg name="fast" default="false" doc="run as fast as possible instead of at realtime_factor"/>
  <arg name="realtime_factor" default="1" doc="simulated seconds per wall second"/>
  <arg name="stereo_rate" default="2" doc="stereo pairs per simulated second; 0 disables the camera"/>
  <arg name="raw_images" default="true" doc="republish the compressed images as raw images"/>
  <arg name="rviz" default="false" doc="start rviz (config/sar_slam.rviz, fixed frame odom)"/>

  <param name="/use_sim_time" value="true"/>

  <node pkg="sar_slam" type="sim_node" name="sim" output="screen" required="true">
    <param name="scene" value="$(arg scene)"/>
    <param name="realtime_factor" value="$(eval 0 if str(fast).lower() == 'true' else realtime_factor)"/>
    <param name="sim/robot" value="$(arg robot)"/>
    <param name="sim/laser" value="$(arg laser)"/>
    <param name="sim/seed" value="$(arg seed)"/>
    <param name="sim/stereo_rate" value="$(arg stereo_rate)"/>
  </node>

  <param name="robot_description" textfile="$(find sar_slam)/urdf/$(arg robot).urdf"/>
  <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher"/>

  <group if="$(arg raw_images)">
    <node pkg="sar_slam" type="image_republisher_node" name="left_republisher">
      <remap from="in" to="/stereo/left/image_raw/compressed"/>
      <remap from="out" to="/stereo/left/image_raw"/>
    </node>
    <node pkg="sar_slam" type="image_republisher_node" name="right_republisher">
      <remap from="in" to="/stereo/right/image_raw/compressed"/>
      <remap from="out" to="/stereo/right/image_raw"/>
    </node>
  </group>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find sar_slam)/config/sar_slam.rviz -f odom"/>
</launch>
