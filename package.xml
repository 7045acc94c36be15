<?xml version="1.0"?>
<package format="2">
  <name>sar_slam</name>
  <version>0.1.0</version>
  <description>
    Search-and-rescue SLAM for a 2-D laser, wheel odometry and a stereo camera: a DP-SLAM particle
    grid, an iterated-EKF sub-map level and a topological graph with multi-level relaxation and
    SIFT loop closure, A* planning and coverage-driven exploration. ROS-free core plus thin nodes.
  </description>
  <maintainer email="sar_slam@example.org">sar_slam maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <build_export_depend>message_runtime</build_export_depend>
  <exec_depend>message_runtime</exec_depend>

  <depend>roscpp</depend>
  <depend>camera_calibration_parsers</depend>
  <depend>camera_info_manager</depend>
  <depend>cv_bridge</depend>
  <depend>image_transport</depend>
  <depend>message_filters</depend>
  <depend>rosbag</depend>
  <depend>roslib</depend>
  <depend>rosgraph_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_msgs</depend>
  <depend>tf2_geometry_msgs</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>diagnostic_updater</depend>
  <depend>eigen</depend>
  <depend>libopencv-dev</depend>
  <depend>yaml-cpp</depend>
  <depend>urdfdom</depend>
  <depend>libjemalloc-dev</depend>

  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>rviz</exec_depend>
  <exec_depend>python3-yaml</exec_depend>

  <test_depend>rostest</test_depend>
  <test_depend>gtest</test_depend>
  <test_depend>rospy</test_depend>
  <test_depend>python3-numpy</test_depend>
</package>
