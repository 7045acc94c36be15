<?xml version="1.0"?>
<!--
  Replays a recorded bag into the live system on simulated time, optionally with rviz, the robot
  model and a saved map.

    roslaunch sar_slam replay.launch bag:=/abs/path/run.bag [rate:=10] [start:=30] [rviz:=true]
        [robot:=pioneer3dx|crawler] [map_yaml:=/abs/path/map.yaml]

  rosbag play publishes /clock from the bag's stamps (its clock option) and every node runs on it
  (/use_sim_time), so stamps from the dataset tools, which start at the log's own times, work as
  they are. Include this file from a launch that starts the mapping nodes to map the bag live.

  robot:= loads urdf/ROBOT.urdf into robot_description and starts robot_state_publisher, which
  publishes base_link -> sensors on /tf_static. Leave it at none for bags that carry their own
  base_link -> base_laser (carmen_to_bag writes the log's laser offset there): two publishers of the
  same frame would fight. With none, robot_description is urdf/footprint.urdf, a disc on base_link
  with a wedge pointing forward and no joint, so rviz's RobotModel shows the robot's place without
  any transform being published.
-->
<launch>
  <arg name="bag" doc="(required) absolute path of the bag to replay"/>
  <arg name="rate" default="1" doc="playback speed, a multiple of real time"/>
  <arg name="start" default="0" doc="seconds into the bag to start from"/>
  <arg name="delay" default="0.5"
       doc="wall seconds rosbag waits after advertising each topic, so subscribers connect first"/>
  <arg name="play_args" default="" doc="further rosbag play options, e.g. '--wait-for-subscribers'"/>
  <arg name="rviz" default="false" doc="start rviz with config/sar_slam.rviz"/>
  <arg name="robot" default="none" doc="none (the bag's own tf; rviz draws urdf/footprint.urdf), pioneer3dx or crawler: the robot model to publish"/>
  <arg name="map_yaml" default=""
       doc="a saved map_server yaml to serve on /map (map_publisher_node); empty for none"/>

  <param name="/use_sim_time" value="true"/>

  <node pkg="rosbag" type="play" name="player" output="screen"
        args="--clock -r $(arg rate) -s $(arg start) -d $(arg delay) $(arg play_args) $(arg bag)"/>

  <param if="$(eval robot == 'none')" name="robot_description"
         textfile="$(find sar_slam)/urdf/footprint.urdf"/>
  <group unless="$(eval robot == 'none')">
    <param name="robot_description" textfile="$(find sar_slam)/urdf/$(arg robot).urdf"/>
    <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher"/>
  </group>

  <node if="$(eval map_yaml != '')" pkg="sar_slam" type="map_publisher_node" name="map_publisher"
        output="screen" required="true">
    <param name="yaml" value="$(arg map_yaml)"/>
  </node>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find sar_slam)/config/sar_slam.rviz"/>
</launch>
