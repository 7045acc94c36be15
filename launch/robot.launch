<?xml version="1.0"?>
<!--
  The real robot: the Hokuyo laser, the stereo camera and the robot model.

    roslaunch sar_slam robot.launch [robot:=pioneer|crawler] [laser_port:=/dev/ttyACM0]
        [laser_transport:=serial|tcp] [laser_host:=192.168.0.10] [left_device:=/dev/video0]
        [right_device:=/dev/video1] [stereo_source:=devices|side_by_side] [stereo:=true]

  lrf_driver_node speaks SCIP 2.0 to the URG-04LX (USB serial) or an Ethernet Hokuyo (tcp) and
  publishes /scan in base_laser; stereo_driver_node publishes /stereo/{left,right}/image_raw and
  camera_info in the optical frames of the URDF, with the calibrations stereo_calibrate wrote
  (camera_info_manager's default place is ~/.ros/camera_info/NAME.yaml). robot_state_publisher
  publishes base_link -> sensors from urdf/ROBOT.urdf. Both drivers refuse to start on a bad
  parameter with a message saying what to fix, and reconnect when a device drops out later.
-->
<launch>
  <arg name="robot" default="pioneer" doc="pioneer (Pioneer 3-DX) or crawler"/>
  <arg name="laser_transport" default="serial" doc="serial (URG-04LX over USB) or tcp (Ethernet Hokuyo)"/>
  <arg name="laser_port" default="/dev/ttyACM0" doc="serial device of the laser"/>
  <arg name="laser_baud" default="115200" doc="serial rate (ignored over USB)"/>
  <arg name="laser_host" default="192.168.0.10" doc="address of an Ethernet laser"/>
  <arg name="laser_tcp_port" default="10940" doc="TCP port of an Ethernet laser"/>
  <arg name="stereo" default="true" doc="start the stereo camera"/>
  <arg name="stereo_source" default="devices" doc="devices (two cameras) or side_by_side (one camera, split)"/>
  <arg name="left_device" default="/dev/video0" doc="left camera, or the side-by-side camera"/>
  <arg name="right_device" default="/dev/video1" doc="right camera (unused for side_by_side)"/>
  <arg name="stereo_rate" default="10" doc="camera frame rate, Hz"/>
  <arg name="left_calibration" default="file://$(env HOME)/.ros/camera_info/left.yaml"
       doc="camera_info URL of the left camera"/>
  <arg name="right_calibration" default="file://$(env HOME)/.ros/camera_info/right.yaml"
       doc="camera_info URL of the right camera"/>

  <arg name="urdf" value="$(eval 'pioneer3dx' if robot in ('pioneer', 'pioneer3dx') else robot)"/>
  <param name="robot_description" textfile="$(find sar_slam)/urdf/$(arg urdf).urdf"/>
  <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher"/>

  <node pkg="sar_slam" type="lrf_driver_node" name="lrf_driver" output="screen" required="true">
    <param name="transport" value="$(arg laser_transport)"/>
    <param name="port" value="$(arg laser_port)"/>
    <param name="baud" value="$(arg laser_baud)"/>
    <param name="host" value="$(arg laser_host)"/>
    <param name="tcp_port" value="$(arg laser_tcp_port)"/>
    <param name="frame_id" value="base_laser"/>
    <param name="wait_for_device" value="5.0"/>
  </node>

  <node if="$(arg stereo)" pkg="sar_slam" type="stereo_driver_node" name="stereo_driver" output="screen">
    <param name="source" value="$(arg stereo_source)"/>
    <param name="left" value="$(arg left_device)"/>
    <param name="right" value="$(arg right_device)"/>
    <param name="rate" value="$(arg stereo_rate)"/>
    <param name="left_camera_info_url" value="$(arg left_calibration)"/>
    <param name="right_camera_info_url" value="$(arg right_calibration)"/>
  </node>
</launch>
