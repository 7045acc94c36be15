#include "sar_slam/ros/dpslam_node.h"

#include "sar_slam/core/dpslam/particle_statistics.h"
#include "sar_slam/core/grid/map_io.h"
#include "sar_slam/ros/msg_conversion.h"
#include "sar_slam/ros/node_constants.h"
#include "sar_slam/ros/submap_conversion.h"

#include <geometry_msgs/PoseArray.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <nav_msgs/MapMetaData.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Path.h>
#include <std_msgs/Float64.h>

#include <algorithm>
#include <chrono>
#include <exception>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>
#include <vector>

namespace sar_slam::ros_bridge {

namespace {

namespace fs = std::filesystem;

const char* ToString(tf2_ros::filter_failure_reasons::FilterFailureReason reason) {
  switch (reason) {
    case tf2_ros::filter_failure_reasons::OutTheBack: return "tf_too_old";
    case tf2_ros::filter_failure_reasons::EmptyFrameID: return "tf_empty_frame_id";
    case tf2_ros::filter_failure_reasons::Unknown: break;
  }
  // The MessageFilter's queue overflowed, or the transform never came while the scan waited.
  return "tf_not_available";
}

}  // namespace

std::uint64_t DpSlamNodeStats::total_dropped() const {
  std::uint64_t total = 0;
  for (const auto& [reason, count] : dropped) total += count;
  return total;
}

DpSlamNode::DpSlamNode(ros::NodeHandle nh, ros::NodeHandle private_nh, const core::DpSlamNodeOptions& options)
    : options_(options),
      tf_buffer_(ros::Duration(kTfCacheSeconds)),
      // tf arrives on the queue the scans do, not on a thread of its own: tf2_ros's MessageFilter
      // registers a waiting scan's request before it queues the scan, and a transform inserted
      // between the two (from another thread) fires the request while the scan is not yet queued:
      // the scan is then stranded, or comes out after a newer one and is dropped as
      // stamp_not_increasing. One thread for both makes that impossible.
      tf_listener_(tf_buffer_, nh, /*spin_thread=*/false),
      tf_(tf_buffer_),
      updater_(nh, private_nh),
      filter_(std::make_unique<core::DpSlamFilter>(options.dpslam, options.seed)),
      cutter_(std::make_unique<core::SubmapCutter>(options.submap)) {
  // Latched, as gmapping and map_server do: rviz or a planner that starts later still gets the map.
  map_pub_ = nh.advertise<nav_msgs::OccupancyGrid>(Relative(kMapTopic), kLatchedQueueSize, true);
  metadata_pub_ = nh.advertise<nav_msgs::MapMetaData>(Relative(kMapMetadataTopic), kLatchedQueueSize, true);
  pose_pub_ = nh.advertise<geometry_msgs::PoseWithCovarianceStamped>(Relative(kDpSlamPoseTopic), kPublisherQueueSize);
  particles_pub_ = nh.advertise<geometry_msgs::PoseArray>(Relative(kDpSlamParticlesTopic), kPublisherQueueSize);
  entropy_pub_ = private_nh.advertise<std_msgs::Float64>("entropy", kPublisherQueueSize);
  // Not latched: every sub-map matters to the levels above, so they get a deep queue instead.
  submap_pub_ = nh.advertise<sar_slam::Submap>(Relative(kDpSlamSubmapTopic), kSubmapQueueSize);
  if (options_.publish_trajectory) {
    trajectory_pub_ = nh.advertise<nav_msgs::Path>(Relative(kTrajectoryTopic), kLatchedQueueSize, true);
  }
  ros::NodeHandle service_nh(private_nh);
  service_nh.setCallbackQueue(&service_queue_);
  save_map_srv_ = service_nh.advertiseService("save_map", &DpSlamNode::SaveMap, this);
  reset_srv_ = service_nh.advertiseService("reset", &DpSlamNode::Reset, this);
  save_state_srv_ = service_nh.advertiseService("save_state", &DpSlamNode::SaveState, this);
  load_state_srv_ = service_nh.advertiseService("load_state", &DpSlamNode::LoadState, this);
  // slam_gmapping's: the current map on request, in the node's namespace.
  ros::NodeHandle map_service_nh(nh);
  map_service_nh.setCallbackQueue(&service_queue_);
  dynamic_map_srv_ = map_service_nh.advertiseService("dynamic_map", &DpSlamNode::DynamicMap, this);

  updater_.setHardwareID("none");
  updater_.add("DP-SLAM", this, &DpSlamNode::Diagnose);
  // On the wall clock: diagnostics go on when a replay's clock pauses or ends, which is when an
  // operator looks at them (diagnostic_updater's own update() waits for ROS time to advance).
  diagnostics_timer_ = nh.createWallTimer(ros::WallDuration(options_.diagnostic_period),
                                          [this](const ros::WallTimerEvent&) { updater_.force_update(); });

  // Started before the subscription, so the first scan finds it waiting.
  worker_ = std::thread([this] { WorkerLoop(); });
  submap_worker_ = std::thread([this] { SubmapLoop(); });

  const auto queue = static_cast<std::uint32_t>(options_.scan_queue_size);
  scan_sub_.subscribe(nh, Relative(kScanTopic), queue);
  scan_sub_.registerCallback(&DpSlamNode::OnScanReceived, this);
  scan_filter_ = std::make_unique<MessageFilter>(scan_sub_, tf_buffer_, options_.odom_frame, queue, nh);
  scan_filter_->registerCallback(&DpSlamNode::OnScan, this);
  scan_filter_->registerFailureCallback(
      [this](const sensor_msgs::LaserScan::ConstPtr& msg, tf2_ros::filter_failure_reasons::FilterFailureReason reason) {
        OnTfFailure(msg, reason);
      });

  if (options_.publish_map_to_odom) {
    tf_timer_ = nh.createTimer(ros::Duration(options_.transform_publish_period), &DpSlamNode::PublishMapToOdom, this);
  }
  service_spinner_ = std::make_unique<ros::AsyncSpinner>(1, &service_queue_);
  service_spinner_->start();
}

DpSlamNode::~DpSlamNode() {
  service_spinner_->stop();  // waits for a service in progress
  {
    std::lock_guard<std::mutex> lock(slot_mutex_);
    stop_ = true;
  }
  slot_cv_.notify_all();
  if (worker_.joinable()) worker_.join();
  {
    std::lock_guard<std::mutex> lock(submap_mutex_);
    submap_stop_ = true;
  }
  submap_cv_.notify_all();
  if (submap_worker_.joinable()) submap_worker_.join();  // builds and publishes what is queued first
}

DpSlamNodeStats DpSlamNode::stats() const {
  std::lock_guard<std::mutex> lock(stats_mutex_);
  return stats_;
}

void DpSlamNode::OnScanReceived(const sensor_msgs::LaserScan::ConstPtr& /*msg*/) {
  std::lock_guard<std::mutex> lock(stats_mutex_);
  ++stats_.received;
  last_scan_wall_ = ros::WallTime::now();
}

void DpSlamNode::Drop(const std::string& reason, const std::string& detail) {
  {
    std::lock_guard<std::mutex> lock(stats_mutex_);
    ++stats_.dropped[reason];
  }
  ROS_WARN_STREAM_THROTTLE(5.0, "dpslam: dropped a scan (" << reason << "): " << detail
                                    << " (counts by reason on /diagnostics)");
}

void DpSlamNode::OnTfFailure(const sensor_msgs::LaserScan::ConstPtr& msg,
                             tf2_ros::filter_failure_reasons::FilterFailureReason reason) {
  {
    std::lock_guard<std::mutex> lock(stats_mutex_);
    ++stats_.tf_dropped;
  }
  std::ostringstream detail;
  detail << "no transform from '" << msg->header.frame_id << "' to '" << options_.odom_frame << "' at "
         << msg->header.stamp << "; is the odometry publishing tf, and base_frame -> laser frame?";
  Drop(ToString(reason), detail.str());
}

void DpSlamNode::OnScan(const sensor_msgs::LaserScan::ConstPtr& msg) {
  {
    std::lock_guard<std::mutex> lock(stats_mutex_);
    ++stats_.passed_tf;
  }
  core::ScanInput input;
  input.scan = FromRosScan(*msg);
  core::ScanVerdict verdict;
  std::size_t first_beam_count = 0;
  double last_used_stamp = 0.0;
  core::BeamCounts beams;
  {
    std::lock_guard<std::mutex> lock(gate_mutex_);
    verdict = gate_.Check(input.scan);
    first_beam_count = gate_.beam_count();
    last_used_stamp = gate_.last_stamp();
    beams = gate_.beam_counts();
  }
  if (verdict != core::ScanVerdict::kAccepted) {
    std::ostringstream detail;
    detail << "stamp " << msg->header.stamp << ", " << msg->ranges.size() << " beams";
    if (verdict == core::ScanVerdict::kInvalidHeader) detail << ": " << core::ValidateScan(input.scan);
    if (verdict == core::ScanVerdict::kBeamCountChanged) detail << " (the first scan had " << first_beam_count << ")";
    if (verdict == core::ScanVerdict::kNoUsableBeams) detail << ", every range NaN, -inf or below range_min";
    if (verdict == core::ScanVerdict::kStampNotIncreasing) {
      detail << ", not newer than the last scan used (" << ToRosTime(last_used_stamp)
             << "); if a replay was started again, call ~reset to map it anew (~save_state first keeps the map)";
    }
    Drop(core::ToString(verdict), detail.str());
    return;
  }
  // The MessageFilter has seen the laser frame in odom at this stamp; odom -> base_link is that
  // chain's first part, so this interpolates. A moving odometry is never held or extrapolated.
  const Pose2DLookup odom = tf_.LookupPose2D(options_.odom_frame, options_.base_frame, msg->header.stamp);
  if (!odom.ok()) {
    Drop(std::string("no_odometry_at_stamp: ") + ToString(odom.failure), odom.error);
    return;
  }
  const Pose2DLookup mount = tf_.LookupPose2D(options_.base_frame, msg->header.frame_id, ros::Time(0));
  if (!mount.ok()) {
    Drop(std::string("no_laser_mount_transform: ") + ToString(mount.failure), mount.error);
    return;
  }
  switch (ClassifyLaserPlane(mount.tilt)) {
    case LaserPlane::kLevel: break;
    case LaserPlane::kUpsideDown:
      core::MirrorBeamAngles(&input.scan);
      ROS_INFO_STREAM_ONCE("dpslam: laser frame '" << msg->header.frame_id << "' is mounted upside down in '"
                                                   << options_.base_frame << "': its beams are mirrored");
      break;
    case LaserPlane::kTilted: {
      std::ostringstream detail;
      detail << "laser frame '" << msg->header.frame_id << "' is tilted " << mount.tilt * 180.0 / M_PI
             << " deg from '" << options_.base_frame << "' (more than " << kMaxLaserTiltRadians * 180.0 / M_PI
             << " deg from level or upside down): its scans do not lie in the map's plane";
      Drop("laser_plane_tilted", detail.str());
      return;
    }
  }
  core::ScanVerdict odometry;
  double jump = 0.0;
  {
    std::lock_guard<std::mutex> lock(gate_mutex_);
    odometry = gate_.CheckOdometry(input.scan.stamp, *odom.pose, &input.odom_pose);
    input.odom_correction = gate_.odometry_correction();
    jump = gate_.last_jump();
    if (odometry == core::ScanVerdict::kAccepted) gate_.MarkUsed(input.scan.stamp, input.odom_pose);
  }
  if (odometry != core::ScanVerdict::kAccepted) {
    std::ostringstream detail;
    detail << "stamp " << msg->header.stamp << ": " << options_.odom_frame << " -> " << options_.base_frame << " moved "
           << jump << " m since the last scan used (more than " << core::kMaxOdometryStep << " m and "
           << core::kMaxOdometrySpeed << " m/s allow): taken as a jump of the odometry (a restarted base driver or a"
           << " bad message); the scan is dropped and the odometry continued from the last scan's pose";
    Drop(core::ToString(odometry), detail.str());
    return;
  }
  input.laser_mount = *mount.pose;
  {
    std::lock_guard<std::mutex> lock(stats_mutex_);
    stats_.beams += beams;
  }
  if (beams.invalid > 0) {
    ROS_WARN_STREAM_THROTTLE(10.0, "dpslam: " << beams.invalid << " of the " << input.scan.ranges.size()
                                              << " ranges of a scan are NaN (REP-117: an erroneous reading);"
                                                 " those beams are ignored, the rest used (counts on /diagnostics)");
  }

  bool replaced = false;
  {
    std::lock_guard<std::mutex> lock(slot_mutex_);
    if (pending_.size() >= kPendingScans) {
      pending_.pop_front();
      replaced = true;
    }
    pending_.push_back(std::move(input));
  }
  slot_cv_.notify_one();
  if (replaced) {
    Drop("busy", "the filter was still busy with earlier scans and " + std::to_string(kPendingScans) +
                     " were waiting; the oldest of them was dropped");
  }
}

void DpSlamNode::WorkerLoop() {
  while (true) {
    core::ScanInput input;
    {
      std::unique_lock<std::mutex> lock(slot_mutex_);
      slot_cv_.wait(lock, [this] { return stop_ || !pending_.empty(); });
      if (stop_) return;
      input = std::move(pending_.front());
      pending_.pop_front();
    }
    Process(input);
  }
}

void DpSlamNode::Process(const core::ScanInput& input) {
  std::lock_guard<std::mutex> filter_lock(filter_mutex_);
  const auto start = std::chrono::steady_clock::now();
  if (continue_odometry_) {
    filter_->ContinueOdometryFrom(input.odom_pose);
    continue_odometry_ = false;
  }
  filter_->AddScan(input.scan, input.odom_pose, input.laser_mount);
  CutSubmap(input);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  const double stamp = input.scan.stamp;
  last_scan_stamp_ = stamp;
  const core::Pose2D best = filter_->BestPose();
  const std::vector<core::WeightedPose> particles = filter_->Particles();
  {
    std::lock_guard<std::mutex> lock(stats_mutex_);
    ++stats_.processed;
    stats_.last_processing_seconds = seconds;
    stats_.max_processing_seconds = std::max(stats_.max_processing_seconds, seconds);
    stats_.total_processing_seconds += seconds;
    stats_.particles = particles.size();
    stats_.effective_sample_size = filter_->last_effective_sample_size();
    stats_.resamplings = filter_->resamplings();
    stats_.prior_floor = filter_->prior_floor();
    stats_.odometry_scale = filter_->odometry_scale();
    // gmapping's convention: map -> odom places the odometry under the best particle's pose.
    // input.odom_pose is the measured odometry behind the correction bridging its jumps.
    map_to_odom_ = best * input.odom_pose.inverse() * input.odom_correction;
  }

  const std::optional<core::PoseWithCovariance> moments = core::WeightedPoseMoments(particles);
  if (moments) {
    pose_pub_.publish(ToRosPoseWithCovariance({stamp, options_.map_frame, *moments}));
    const std::optional<double> entropy = core::GaussianEntropy(moments->covariance);
    if (entropy) {
      std_msgs::Float64 msg;
      msg.data = *entropy;
      entropy_pub_.publish(msg);
    }
  }
  std::vector<core::Pose2D> poses;
  poses.reserve(particles.size());
  for (const core::WeightedPose& p : particles) poses.push_back(p.pose);
  particles_pub_.publish(ToRosPoseArray(poses, stamp, options_.map_frame));

  if (!last_map_stamp_ || stamp - *last_map_stamp_ >= options_.map_update_interval) {
    const nav_msgs::OccupancyGrid map = ToRosOccupancyGrid(filter_->BestMap(), stamp, options_.map_frame);
    metadata_pub_.publish(map.info);
    map_pub_.publish(map);
    if (options_.publish_trajectory) trajectory_pub_.publish(ToRosPath(filter_->BestTrajectory(), options_.map_frame));
    last_map_stamp_ = stamp;
    std::lock_guard<std::mutex> lock(stats_mutex_);
    ++stats_.map_updates;
  }
}

void DpSlamNode::CutSubmap(const core::ScanInput& input) {
  if (!cutter_->Push(input.scan, input.odom_pose, input.laser_mount)) return;
  core::Trajectory2D best = filter_->BestTrajectory();
  best.erase(best.begin(), best.begin() + static_cast<std::ptrdiff_t>(cutter_first_scan_));
  core::FrozenSubmap frozen = cutter_->Freeze(best, filter_->Particles());
  {
    std::lock_guard<std::mutex> lock(submap_mutex_);
    submap_queue_.push_back(std::move(frozen));
  }
  submap_cv_.notify_one();
}

void DpSlamNode::RestartSubmaps(std::size_t first_scan) {
  std::size_t discarded = 0;
  {
    std::lock_guard<std::mutex> lock(submap_mutex_);
    discarded = submap_queue_.size();
    submap_queue_.clear();
  }
  if (discarded > 0) {
    ROS_INFO_STREAM("dpslam: " << discarded << " sub-map(s) of the map given up were not published");
  }
  cutter_ = std::make_unique<core::SubmapCutter>(options_.submap, cutter_->next_id());
  cutter_first_scan_ = first_scan;
}

void DpSlamNode::SubmapLoop() {
  while (true) {
    core::FrozenSubmap frozen;
    {
      std::unique_lock<std::mutex> lock(submap_mutex_);
      submap_cv_.wait(lock, [this] { return submap_stop_ || !submap_queue_.empty(); });
      if (submap_queue_.empty()) return;  // stopping, nothing left
      frozen = std::move(submap_queue_.front());
      submap_queue_.pop_front();
    }
    submap_pub_.publish(ToRosSubmap(core::BuildSubmapGrid(frozen), options_.map_frame));
    std::lock_guard<std::mutex> lock(stats_mutex_);
    ++stats_.submaps;
  }
}

void DpSlamNode::PublishMapToOdom(const ros::TimerEvent& /*event*/) {
  std::optional<core::Pose2D> map_to_odom;
  {
    std::lock_guard<std::mutex> lock(stats_mutex_);
    map_to_odom = map_to_odom_;
  }
  if (!map_to_odom) return;  // nothing is known before the first scan: publish nothing
  // Future-dated, so a lookup at the newest sensor stamp (which lags the clock) finds it.
  const ros::Time stamp = ros::Time::now() + ros::Duration(options_.transform_tolerance);
  // A simulated clock can stand still between two timer events (a paused or ended replay, or a
  // timer catching up); tf2 rejects a second transform at the same stamp (TF_REPEATED_DATA). A clock
  // that jumps back (a replay started again) is passed on: listeners reset their buffers on it.
  if (stamp == last_map_to_odom_stamp_) return;
  last_map_to_odom_stamp_ = stamp;
  tf_broadcaster_.sendTransform(
      ToRosTransformStamped(*map_to_odom, FromRosTime(stamp), options_.map_frame, options_.odom_frame));
}

bool DpSlamNode::SaveMap(SaveFile::Request& request, SaveFile::Response& response) {
  std::lock_guard<std::mutex> lock(filter_mutex_);
  if (filter_->scans_processed() == 0) {
    response.success = false;
    response.message = "no scan processed yet: there is no map to save (is /scan arriving? see /diagnostics)";
    return true;
  }
  if (request.path.empty()) {
    response.success = false;
    response.message = "path is empty: give a prefix, e.g. /tmp/office writes /tmp/office.pgm and /tmp/office.yaml";
    return true;
  }
  try {
    const core::MapData map = filter_->BestMap();
    core::SaveMap(map, request.path);
    std::ostringstream message;
    message << "wrote " << request.path << ".pgm and " << request.path << ".yaml (" << map.width << " x "
            << map.height << " cells of " << map.resolution << " m, " << filter_->scans_processed() << " scans)";
    response.success = true;
    response.message = message.str();
  } catch (const std::exception& error) {
    response.success = false;
    response.message = std::string("cannot save the map: ") + error.what();
  }
  return true;
}

bool DpSlamNode::DynamicMap(nav_msgs::GetMap::Request& /*request*/, nav_msgs::GetMap::Response& response) {
  std::lock_guard<std::mutex> lock(filter_mutex_);
  if (!last_scan_stamp_) {
    ROS_WARN_THROTTLE(5.0, "dpslam: dynamic_map asked before the first scan was processed: no map yet");
    return false;  // as slam_gmapping: the call fails until there is a map
  }
  response.map = ToRosOccupancyGrid(filter_->BestMap(), *last_scan_stamp_, options_.map_frame);
  return true;
}

void DpSlamNode::DiscardPending(const std::string& service) {
  std::size_t discarded = 0;
  {
    std::lock_guard<std::mutex> lock(slot_mutex_);
    discarded = pending_.size();
    pending_.clear();
  }
  for (std::size_t i = 0; i < discarded; ++i) {
    Drop(service, "a scan waiting for the filter was discarded by ~" + service + ": it belongs to the map given up");
  }
}

bool DpSlamNode::Reset(std_srvs::Trigger::Request& /*request*/, std_srvs::Trigger::Response& response) {
  std::lock_guard<std::mutex> filter_lock(filter_mutex_);
  DiscardPending("reset");
  filter_ = std::make_unique<core::DpSlamFilter>(options_.dpslam, options_.seed);
  RestartSubmaps(0);
  continue_odometry_ = false;
  last_map_stamp_.reset();
  last_scan_stamp_.reset();
  {
    std::lock_guard<std::mutex> lock(gate_mutex_);
    gate_.Reset();
  }
  {
    std::lock_guard<std::mutex> lock(stats_mutex_);
    map_to_odom_.reset();
  }
  response.success = true;
  response.message = "started a new map with seed " + std::to_string(options_.seed) +
                     "; map -> odom is published again after the next scan";
  ROS_INFO_STREAM("dpslam: " << response.message);
  return true;
}

bool DpSlamNode::SaveState(SaveFile::Request& request, SaveFile::Response& response) {
  std::lock_guard<std::mutex> lock(filter_mutex_);
  if (request.path.empty()) {
    response.success = false;
    response.message = "path is empty: give the state file's name, e.g. /tmp/office.state";
    return true;
  }
  // A regular file is written beside the target and renamed over it once complete, so a failed
  // write (a full disk) leaves the last good state in place. Anything else (a FIFO, a device) is
  // written directly.
  std::error_code error;
  const bool replace = !fs::exists(request.path, error) || fs::is_regular_file(request.path, error);
  const std::string target = replace ? request.path + ".partial" : request.path;
  std::ofstream out(target, std::ios::binary);
  core::Status status = out ? filter_->SaveState(out) : core::Status::Error("cannot open it for writing");
  out.close();
  if (status.ok() && !out) status = core::Status::Error("write failed");
  if (replace && status.ok()) {
    fs::rename(target, request.path, error);
    if (error) status = core::Status::Error("cannot rename " + target + " to it: " + error.message());
  }
  if (replace && !status.ok()) fs::remove(target, error);
  response.success = status.ok();
  response.message = response.success ? "wrote the state after " + std::to_string(filter_->scans_processed()) +
                                            " scans to " + request.path
                                      : "cannot save the state to '" + request.path + "': " + status.message() +
                                            " (a state file already there is unchanged)";
  return true;
}

bool DpSlamNode::LoadState(SaveFile::Request& request, SaveFile::Response& response) {
  std::lock_guard<std::mutex> lock(filter_mutex_);
  std::ifstream in(request.path, std::ios::binary);
  const core::Status status = in ? filter_->LoadState(in) : core::Status::Error("cannot open it for reading");
  response.success = status.ok();
  if (!status.ok()) {
    response.message = "cannot load the state from '" + request.path + "': " + status.message() +
                       " (the running map is unchanged)";
    return true;
  }
  // The loaded run's sub-maps were cut (and published) by the run that saved it: cut anew from here.
  DiscardPending("load_state");
  RestartSubmaps(filter_->scans_processed());
  continue_odometry_ = true;
  last_map_stamp_.reset();
  last_scan_stamp_.reset();
  if (filter_->scans_processed() > 0) last_scan_stamp_ = filter_->BestTrajectory().back().stamp;
  {
    std::lock_guard<std::mutex> stats_lock(stats_mutex_);
    map_to_odom_.reset();
  }
  response.message = "loaded " + request.path + ": " + std::to_string(filter_->scans_processed()) +
                     " scans mapped; mapping continues with the next scan, map -> odom after it. The robot"
                     " must stand where the saved run stopped: the next scan is taken to be there, whatever"
                     " its odometry (a restarted driver begins a new odometry frame)";
  ROS_INFO_STREAM("dpslam: " << response.message);
  return true;
}

void DpSlamNode::Diagnose(diagnostic_updater::DiagnosticStatusWrapper& status) {
  const DpSlamNodeStats s = stats();
  std::optional<ros::WallTime> last_scan;
  {
    std::lock_guard<std::mutex> lock(stats_mutex_);
    last_scan = last_scan_wall_;
  }
  // amcl's checkLaserReceived: a silent scan topic is the most common set-up mistake.
  constexpr double kSilentSeconds = 5.0;
  const double silent = last_scan ? (ros::WallTime::now() - *last_scan).toSec() : 0.0;
  if (s.received == 0) {
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN,
                   "no scan received yet on " + scan_sub_.getTopic() + " (is the scan topic remapped?)");
  } else if (silent > kSilentSeconds) {
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN, "no scan for " + std::to_string(silent) + " s");
  } else if (s.processed == 0) {
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN,
                   "scans arrive but none was processed: check tf " + options_.odom_frame + " -> " + options_.base_frame);
  } else if (s.total_dropped() > 0) {
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN, "mapping; some scans were dropped (see the counts)");
  } else {
    status.summary(diagnostic_msgs::DiagnosticStatus::OK, "mapping");
  }
  status.add("scans received", s.received);
  status.add("scans processed", s.processed);
  status.add("scans waiting for tf", s.waiting_for_tf());
  status.add("scans dropped", s.total_dropped());
  for (const auto& [reason, count] : s.dropped) status.add("dropped: " + reason, count);
  status.add("beams: hits", s.beams.hits);
  status.add("beams: no return (+inf or beyond range_max)", s.beams.no_return);
  status.add("beams: too close (-inf or below range_min)", s.beams.too_close);
  status.add("beams: invalid (NaN), ignored", s.beams.invalid);
  status.add("map updates", s.map_updates);
  status.add("submaps published", s.submaps);
  status.add("processing time last ms", 1000.0 * s.last_processing_seconds);
  status.add("processing time mean ms", s.processed > 0 ? 1000.0 * s.total_processing_seconds / s.processed : 0.0);
  status.add("processing time max ms", 1000.0 * s.max_processing_seconds);
  status.add("particles", s.particles);
  status.add("effective sample size", s.effective_sample_size);
  status.add("resamplings", s.resamplings);
  status.add("motion prior floor m", s.prior_floor.linear);
  status.add("motion prior floor rad", s.prior_floor.angular);
  status.add("odometry scale", s.odometry_scale);
}

}  // namespace sar_slam::ros_bridge
