// Default topic names, frame names and queue sizes of every sar_slam node, in one place
// (cartographer_ros node_constants.h). Nodes read the actual names from parameters; these are the
// defaults those parameters take, so a launch file that sets nothing gets a consistent system.
//
// Frames follow REP-105 (map -> odom -> base_link -> sensors); topics are absolute, as they are
// recorded in bags and as the datasets tools write them. Remapping still applies to them. The
// dpslam node, slam_gmapping's drop-in, takes its topics relative (Relative below), as gmapping does,
// so a launch's <group ns="robot2"> moves them with the node.
#pragma once

#include <cstdint>

namespace sar_slam::ros_bridge {

/// `topic` without its leading '/': resolved in the node's namespace (the root namespace gives the
/// absolute name back).
constexpr const char* Relative(const char* topic) { return topic[0] == '/' ? topic + 1 : topic; }

// ---- frames (REP-105) ---------------------------------------------------------------------------
/// World-fixed frame of the map; its transform to odom is corrected by SLAM and may jump.
constexpr char kMapFrame[] = "map";
/// World-fixed frame of wheel odometry: continuous, drifts.
constexpr char kOdomFrame[] = "odom";
/// The robot body (rigidly attached, REP-105).
constexpr char kBaseFrame[] = "base_link";
/// The 2-D laser range finder.
constexpr char kLaserFrame[] = "base_laser";
/// The stereo rig and its optical frames (REP-103 camera convention: z forward, x right, y down).
constexpr char kStereoFrame[] = "stereo_link";
constexpr char kStereoLeftOpticalFrame[] = "stereo_left_optical_frame";
constexpr char kStereoRightOpticalFrame[] = "stereo_right_optical_frame";

// ---- sensor input -------------------------------------------------------------------------------
constexpr char kScanTopic[] = "/scan";                    ///< sensor_msgs/LaserScan
constexpr char kOdomTopic[] = "/odom";                    ///< nav_msgs/Odometry, odom -> base_link
constexpr char kGroundTruthOdomTopic[] = "/ground_truth/odom";  ///< nav_msgs/Odometry, never in tf
constexpr char kTfTopic[] = "/tf";                        ///< tf2_msgs/TFMessage
constexpr char kTfStaticTopic[] = "/tf_static";           ///< tf2_msgs/TFMessage, latched
constexpr char kCmdVelTopic[] = "/cmd_vel";               ///< geometry_msgs/Twist
constexpr char kStereoLeftImageTopic[] = "/stereo/left/image_raw";
constexpr char kStereoRightImageTopic[] = "/stereo/right/image_raw";
constexpr char kStereoLeftCameraInfoTopic[] = "/stereo/left/camera_info";
constexpr char kStereoRightCameraInfoTopic[] = "/stereo/right/camera_info";
/// sensor_msgs/CompressedImage, as compressed_image_transport names them (the simulator writes these).
constexpr char kStereoLeftCompressedTopic[] = "/stereo/left/image_raw/compressed";
constexpr char kStereoRightCompressedTopic[] = "/stereo/right/image_raw/compressed";
/// visualization_msgs/MarkerArray: the simulator's true objects of interest.
constexpr char kGroundTruthObjectsTopic[] = "/ground_truth/objects";
constexpr char kClockTopic[] = "/clock";                  ///< rosgraph_msgs/Clock (simulated time)

// ---- outputs ------------------------------------------------------------------------------------
constexpr char kMapTopic[] = "/map";                      ///< nav_msgs/OccupancyGrid, latched
constexpr char kMapMetadataTopic[] = "/map_metadata";     ///< nav_msgs/MapMetaData, latched
constexpr char kTrajectoryTopic[] = "/trajectory";        ///< nav_msgs/Path of the estimated poses
constexpr char kPoseTopic[] = "/pose";                    ///< geometry_msgs/PoseWithCovarianceStamped
constexpr char kDpSlamSubmapTopic[] = "/dpslam/submap";   ///< DP-SLAM's local map for the IEKF level
constexpr char kDpSlamPoseTopic[] = "/dpslam/pose";       ///< PoseWithCovarianceStamped: particle cloud mean
constexpr char kDpSlamParticlesTopic[] = "/dpslam/particles";  ///< geometry_msgs/PoseArray
constexpr char kSubmapsTopic[] = "/submaps";              ///< sub-map constraints (IEKF level)
constexpr char kTopoGraphTopic[] = "/topo/graph";         ///< visualization_msgs/MarkerArray
constexpr char kPlanTopic[] = "/plan";                    ///< nav_msgs/Path from the planner
constexpr char kGoalTopic[] = "/move_base_simple/goal";   ///< geometry_msgs/PoseStamped, rviz's 2D Nav Goal
constexpr char kInitialPoseTopic[] = "/initialpose";      ///< rviz's 2D Pose Estimate
constexpr char kStereoPointsTopic[] = "/stereo/points2";  ///< sensor_msgs/PointCloud2
constexpr char kStereoDisparityTopic[] = "/stereo/disparity";  ///< stereo_msgs/DisparityImage
constexpr char kDiagnosticsTopic[] = "/diagnostics";      ///< diagnostic_msgs/DiagnosticArray

// ---- queue sizes --------------------------------------------------------------------------------
/// Laser scans: ~2 s at 40 Hz, so a scan waiting for tf (tf2_ros::MessageFilter) is not dropped
/// while the odometry that covers its stamp is still in flight.
constexpr std::uint32_t kScanQueueSize = 100;
/// Odometry at up to 100 Hz: 1 s.
constexpr std::uint32_t kOdomQueueSize = 100;
/// Camera images are large and only the newest pair matters to the perception front end.
constexpr std::uint32_t kImageQueueSize = 2;
/// Latched outputs (map, metadata): one message, the latest.
constexpr std::uint32_t kLatchedQueueSize = 1;
/// Regular outputs (paths, poses, markers, diagnostics).
constexpr std::uint32_t kPublisherQueueSize = 10;
/// Sub-maps queued for a slow subscriber (each is one segment of the trajectory: none may be lost).
constexpr std::uint32_t kSubmapQueueSize = 100;

// ---- tf timing ----------------------------------------------------------------------------------
/// How long a node waits for a transform at a message's stamp before it drops the message.
constexpr double kTfLookupTimeoutSeconds = 0.2;
/// How far the newest transform may lag a requested stamp and still be used unchanged (costmap_2d's
/// transform_tolerance); beyond it the lookup is refused.
constexpr double kTfMaxAgeSeconds = 0.1;
/// History tf2 keeps: a scan that waits in its queue behind a slow SLAM update needs transforms older
/// than tf2's 10 s default.
constexpr double kTfCacheSeconds = 60.0;

}  // namespace sar_slam::ros_bridge
