<?xml version="1.0"?>
<!--
  DP-SLAM on live scans (dpslam_node), a drop-in for slam_gmapping: /scan in, /map, /map_metadata,
  /dpslam/pose, /dpslam/particles, /trajectory, ~entropy and map -> odom out.

    roslaunch sar_slam dpslam.launch [scan:=scan] [config:=/abs/path/dpslam.yaml] [rviz:=true]

  On a recording, start the replay beside it (its clock drives the node):
    roslaunch sar_slam dpslam.launch use_sim_time:=true
    roslaunch sar_slam replay.launch bag:=$(rospack find sar_slam)/bags/demo_office.bag

  config is loaded into the node's private namespace first; the frame args are set after it, so
  they win. Every key is checked at start-up (config/dpslam.yaml lists them).
-->
<launch>
  <arg name="scan" default="scan" doc="the sensor_msgs/LaserScan topic"/>
  <arg name="base_frame" default="base_link"/>
  <arg name="odom_frame" default="odom"/>
  <arg name="map_frame" default="map"/>
  <arg name="config" default="$(find sar_slam)/config/dpslam.yaml" doc="yaml of the node's parameters"/>
  <arg name="use_sim_time" default="false"
       doc="true when a bag replay publishes /clock; false leaves /use_sim_time as another launch set it"/>
  <arg name="rviz" default="false" doc="start rviz with config/sar_slam.rviz"/>

  <!-- Set only when asked: replay.launch, included beside this file, sets it true itself. -->
  <param if="$(arg use_sim_time)" name="/use_sim_time" value="true"/>

  <node pkg="sar_slam" type="dpslam_node" name="dpslam" output="screen" required="true">
    <!-- OpenMP threads sleep between the filter's parallel steps instead of spinning, which would
         take the cores from the other nodes (scripts/run says why; the caller's own value wins). -->
    <env name="OMP_WAIT_POLICY" value="$(optenv OMP_WAIT_POLICY passive)"/>
    <remap from="scan" to="$(arg scan)"/>
    <rosparam command="load" file="$(arg config)"/>
    <param name="base_frame" value="$(arg base_frame)"/>
    <param name="odom_frame" value="$(arg odom_frame)"/>
    <param name="map_frame" value="$(arg map_frame)"/>
  </node>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find sar_slam)/config/sar_slam.rviz"/>
</launch>
