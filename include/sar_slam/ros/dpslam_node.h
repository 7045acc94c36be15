// The dpslam node's body: DP-SLAM (core/dpslam/dpslam_filter.h) on live scans, a drop-in for
// slam_gmapping (same topics /scan, /map, /map_metadata, ~entropy and frames map, odom, base_link).
//
// Data flow: /scan -> tf2_ros::MessageFilter (waits, bounded by ~scan_queue_size, until tf has
// odom at the scan's stamp) -> OnScan (spinner thread: header, beam count and stamp checks, the
// odometry and laser mount from tf) -> a short queue (kPendingScans) -> the worker thread runs the
// filter and publishes. The queue takes a short burst (kPendingScans), such as the few scans the
// MessageFilter releases together once a late transform arrives. When it is full, the oldest
// waiting scan is dropped and counted ("busy"): no queue grows without bound, and a filter that
// cannot keep up works on recent data. map -> odom is re-broadcast by a timer on the spinner.
//
// Threads and locks:
//   spinner (ros::spin): scan and tf-failure callbacks, the tf timer, diagnostics.
//   service thread (its own callback queue): save_map, save_state, load_state, reset, dynamic_map. They hold
//     the filter, for as long as a large state takes to write; on their own thread the spinner goes
//     on meanwhile, so map -> odom and diagnostics keep coming and scans keep being counted (the
//     worker waits, so a long call ends in `busy` drops, not in a silent subscriber queue).
//   worker: filter_ (under filter_mutex_, which services also take).
//   slot_mutex_ guards pending_ and stop_; stats_mutex_ guards stats_ and map_to_odom_;
//   gate_mutex_ guards gate_ (the spinner checks scans, reset starts it again).
//   Lock order: filter_mutex_ before stats_mutex_, slot_mutex_, gate_mutex_ and submap_mutex_;
//   those four are never held together.
#pragma once

#include "sar_slam/core/dpslam/dpslam_filter.h"
#include "sar_slam/core/dpslam/dpslam_node_options.h"
#include "sar_slam/core/mapping/pipeline.h"
#include "sar_slam/core/sensors/scan_gate.h"
#include "sar_slam/SaveFile.h"
#include "sar_slam/ros/node_constants.h"
#include "sar_slam/ros/tf_bridge.h"

#include <diagnostic_updater/diagnostic_updater.h>
#include <message_filters/subscriber.h>
#include <nav_msgs/GetMap.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <ros/spinner.h>
#include <sensor_msgs/LaserScan.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/message_filter.h>
#include <tf2_ros/transform_broadcaster.h>
#include <tf2_ros/transform_listener.h>

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

namespace sar_slam::ros_bridge {

/// What the diagnostics report. The counts cover the node's life (~reset and load_state keep them);
/// particles, effective_sample_size, resamplings, prior_floor and odometry_scale are the current
/// filter's own (~reset starts them again).
struct DpSlamNodeStats {
  std::uint64_t received = 0;      ///< messages on the scan topic
  std::uint64_t passed_tf = 0;     ///< scans the MessageFilter let through (tf had their odometry)
  std::uint64_t tf_dropped = 0;    ///< scans the MessageFilter dropped (also in `dropped`)
  std::uint64_t processed = 0;     ///< scans the filter ran on
  std::uint64_t map_updates = 0;   ///< /map publications
  std::uint64_t submaps = 0;       ///< /dpslam/submap publications
  core::BeamCounts beams;          ///< the beams of the scans handed to the filter, by kind (REP-117)
  /// Drops by reason: a ScanVerdict name, "tf_<MessageFilter reason>", "no_odometry_at_stamp: ...",
  /// "no_laser_mount_transform: ...", "laser_plane_tilted", "busy" (replaced in the slot), "reset"
  /// and "load_state" (waiting when the service gave the map up).
  std::map<std::string, std::uint64_t> dropped;
  double last_processing_seconds = 0.0;
  double max_processing_seconds = 0.0;
  double total_processing_seconds = 0.0;
  std::size_t particles = 0;
  double effective_sample_size = 0.0;
  std::size_t resamplings = 0;
  core::PriorFloor prior_floor;  ///< the motion prior's floor the filter uses now (matcher.prior_floor_*)
  double odometry_scale = 1.0;   ///< the scale the filter gives the odometry's steps now (odometry_scale)

  /// Scans still waiting in the MessageFilter for their transform.
  std::uint64_t waiting_for_tf() const { return received - passed_tf - tf_dropped; }
  std::uint64_t total_dropped() const;
};

class DpSlamNode {
 public:
  /// Scans that may wait for the worker; a burst longer than this loses its oldest scans.
  static constexpr std::size_t kPendingScans = 4;

  /// Subscribes, advertises and starts the worker. `options` must have been validated. The scans
  /// and tf are received on `nh`'s callback queue, which one thread must spin (ros::spin()).
  DpSlamNode(ros::NodeHandle nh, ros::NodeHandle private_nh, const core::DpSlamNodeOptions& options);
  ~DpSlamNode();
  DpSlamNode(const DpSlamNode&) = delete;
  DpSlamNode& operator=(const DpSlamNode&) = delete;

  DpSlamNodeStats stats() const;

 private:
  using MessageFilter = tf2_ros::MessageFilter<sensor_msgs::LaserScan>;

  void OnScanReceived(const sensor_msgs::LaserScan::ConstPtr& msg);
  void OnScan(const sensor_msgs::LaserScan::ConstPtr& msg);
  void OnTfFailure(const sensor_msgs::LaserScan::ConstPtr& msg, tf2_ros::filter_failure_reasons::FilterFailureReason reason);
  void Drop(const std::string& reason, const std::string& detail);
  void WorkerLoop();
  void Process(const core::ScanInput& input);
  // Feeds the scan the filter just processed to the sub-map cutter; when a segment is complete it is
  // frozen and queued for SubmapLoop. Called with filter_mutex_ held.
  void CutSubmap(const core::ScanInput& input);
  // Builds each queued sub-map's grid and publishes it, off the filter's thread (a grid of up to
  // max_scans scans would otherwise delay the next scan).
  void SubmapLoop();
  // A new sub-map cutter from scan `first_scan` of the filter on (after ~reset or load_state): the
  // ids go on from the old one's, and frozen sub-maps of the map given up are not published.
  // Called with filter_mutex_ held.
  void RestartSubmaps(std::size_t first_scan);
  // Drops the scans waiting for the worker, counted under the service's name (reset, load_state).
  void DiscardPending(const std::string& service);
  void PublishMapToOdom(const ros::TimerEvent& event);
  bool SaveMap(SaveFile::Request& request, SaveFile::Response& response);
  bool DynamicMap(nav_msgs::GetMap::Request& request, nav_msgs::GetMap::Response& response);
  bool Reset(std_srvs::Trigger::Request& request, std_srvs::Trigger::Response& response);
  // The filter's whole state to and from a file (core DpSlamFilter::SaveState / LoadState), so a
  // mapping run stopped today continues tomorrow from where it stopped.
  bool SaveState(SaveFile::Request& request, SaveFile::Response& response);
  bool LoadState(SaveFile::Request& request, SaveFile::Response& response);
  void Diagnose(diagnostic_updater::DiagnosticStatusWrapper& status);

  const core::DpSlamNodeOptions options_;

  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  tf2_ros::TransformBroadcaster tf_broadcaster_;
  TfBridge tf_;
  message_filters::Subscriber<sensor_msgs::LaserScan> scan_sub_;
  std::unique_ptr<MessageFilter> scan_filter_;
  std::mutex gate_mutex_;  ///< guards gate_
  core::ScanGate gate_;

  ros::Publisher map_pub_;
  ros::Publisher metadata_pub_;
  ros::Publisher pose_pub_;
  ros::Publisher particles_pub_;
  ros::Publisher entropy_pub_;
  ros::Publisher submap_pub_;
  ros::Publisher trajectory_pub_;
  // The services' callbacks; declared before the servers, which take their callbacks off it when
  // they are destroyed.
  ros::CallbackQueue service_queue_;
  ros::ServiceServer save_map_srv_;
  ros::ServiceServer reset_srv_;
  ros::ServiceServer save_state_srv_;
  ros::ServiceServer load_state_srv_;
  ros::ServiceServer dynamic_map_srv_;
  std::unique_ptr<ros::AsyncSpinner> service_spinner_;  ///< serves service_queue_
  ros::Timer tf_timer_;
  ros::Time last_map_to_odom_stamp_;  // spinner thread only
  diagnostic_updater::Updater updater_;
  ros::WallTimer diagnostics_timer_;

  std::mutex filter_mutex_;  ///< guards filter_, continue_odometry_, cutter_, cutter_first_scan_ and the stamps
  std::unique_ptr<core::DpSlamFilter> filter_;
  // Set by load_state: the next scan's odometry is where the saved run's last scan was
  // (DpSlamFilter::ContinueOdometryFrom), whatever frame the odometry has now.
  bool continue_odometry_ = false;
  // Sub-maps of the scans since the filter started, was reset or loaded a state (cutter_first_scan_
  // = scans_processed() then): a loaded state's earlier segments are not cut again.
  std::unique_ptr<core::SubmapCutter> cutter_;
  std::size_t cutter_first_scan_ = 0;
  std::optional<double> last_map_stamp_;
  std::optional<double> last_scan_stamp_;  ///< of the last scan processed; unset before the first

  std::mutex slot_mutex_;  ///< guards pending_ and stop_
  std::condition_variable slot_cv_;
  std::deque<core::ScanInput> pending_;  ///< oldest first, at most kPendingScans
  bool stop_ = false;
  std::thread worker_;

  // Frozen sub-maps waiting for their grids. At most one every few scans, each built in well under
  // a scan's time, so the queue stays short; it is drained before the node stops.
  std::mutex submap_mutex_;  ///< guards submap_queue_ and submap_stop_
  std::condition_variable submap_cv_;
  std::deque<core::FrozenSubmap> submap_queue_;
  bool submap_stop_ = false;
  std::thread submap_worker_;

  mutable std::mutex stats_mutex_;  ///< guards stats_, map_to_odom_ and last_scan_wall_
  DpSlamNodeStats stats_;
  std::optional<core::Pose2D> map_to_odom_;  ///< unset until the first scan is processed
  std::optional<ros::WallTime> last_scan_wall_;
};

}  // namespace sar_slam::ros_bridge
