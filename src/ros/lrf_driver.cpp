#include "sar_slam/ros/lrf_driver.h"

#include "sar_slam/core/drivers/scip_emulator.h"
#include "sar_slam/ros/msg_conversion.h"
#include "sar_slam/ros/node_constants.h"

#include <algorithm>
#include <chrono>

namespace sar_slam::ros_bridge {

using core::drivers::ReadKind;
using core::drivers::ScanRead;

LrfDriver::LrfDriver(ros::NodeHandle nh, ros::NodeHandle private_nh, core::drivers::LrfDriverOptions options)
    : options_(std::move(options)), updater_(nh, private_nh) {
  scan_pub_ = nh.advertise<sensor_msgs::LaserScan>(kScanTopic, kScanQueueSize);
  updater_.setHardwareID("hokuyo " + options_.MakeStream()->Describe());
  updater_.add("SCIP laser", this, &LrfDriver::Diagnose);
}

LrfDriver::~LrfDriver() { Shutdown(); }

core::Status LrfDriver::Connect() {
  stream_ = options_.MakeStream();
  const core::Status opened = stream_->Open();
  if (!opened.ok()) return opened;
  client_ = std::make_unique<core::drivers::ScipClient>(stream_.get(), core::scip::WallSeconds);
  core::Result<core::drivers::SessionInfo> session = client_->Start(options_.MakeRequest());
  if (!session.ok()) {
    stream_->Close();
    return session.status();
  }
  session_ = session.value();
  return core::Status::Ok();
}

core::Status LrfDriver::Start() {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(options_.wait_for_device);
  core::Status connected = Connect();
  while (!connected.ok() && std::chrono::steady_clock::now() < deadline && ros::ok()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    connected = Connect();
  }
  if (!connected.ok()) return connected;
  const double rate = 1.0 / (session_.spec.ScanPeriod() * (session_.command.interval + 1));
  min_rate_ = 0.9 * rate;
  max_rate_ = 1.1 * rate;
  rate_ = std::make_unique<diagnostic_updater::HeaderlessTopicDiagnostic>(
      kScanTopic, updater_, diagnostic_updater::FrequencyStatusParam(&min_rate_, &max_rate_, 0.0, 10));
  {
    std::lock_guard<std::mutex> lock(stats_mutex_);
    stats_.connected = true;
  }
  ROS_INFO_STREAM("lrf_driver: " << session_.spec.model << " on " << stream_->Describe() << ", "
                  << session_.command.Beams() << " beams from steps " << session_.command.start_step << ".."
                  << session_.command.end_step << ", clock offset from TM round trip of "
                  << session_.best_round_trip * 1000.0 << " ms");
  diagnostics_timer_ = ros::NodeHandle().createWallTimer(ros::WallDuration(0.25), [this](const ros::WallTimerEvent&) {
    updater_.update();
  });
  reader_ = std::thread([this] { ReaderLoop(); });
  return core::Status::Ok();
}

void LrfDriver::Shutdown() {
  stop_ = true;
  if (reader_.joinable()) reader_.join();
  diagnostics_timer_.stop();
  if (client_ && stream_ && stream_->is_open()) client_->Stop();
  if (stream_) stream_->Close();
}

LrfStats LrfDriver::stats() const {
  std::lock_guard<std::mutex> lock(stats_mutex_);
  return stats_;
}

void LrfDriver::ReaderLoop() {
  while (!stop_) {
    const ScanRead read = client_->ReadScan(options_.scan_timeout);
    if (read.kind == ReadKind::kTimeout || read.kind == ReadKind::kDisconnected) {
      {
        std::lock_guard<std::mutex> lock(stats_mutex_);
        stats_.connected = false;
        stats_.last_problem = read.problem;
      }
      ROS_WARN_STREAM_THROTTLE(5.0, "lrf_driver: " << read.problem << "; reconnecting");
      Reconnect();
      continue;
    }
    Handle(read);
  }
}

void LrfDriver::Handle(const ScanRead& read) {
  if (read.kind != ReadKind::kScan) {
    std::lock_guard<std::mutex> lock(stats_mutex_);
    if (read.kind == ReadKind::kChecksum) ++stats_.checksum_errors;
    if (read.kind == ReadKind::kTruncated) ++stats_.truncated_scans;
    if (read.kind == ReadKind::kMalformed) ++stats_.malformed_frames;
    if (read.kind == ReadKind::kErrorStatus) ++stats_.error_statuses;
    stats_.last_problem = read.problem;
    ROS_WARN_STREAM_THROTTLE(2.0, "lrf_driver: dropped a frame (" << core::drivers::ReadKindName(read.kind)
                                                                   << "): " << read.problem);
    return;
  }
  if (read.stamp <= last_stamp_) {
    std::lock_guard<std::mutex> lock(stats_mutex_);
    ++stats_.non_monotonic;
    return;
  }
  last_stamp_ = read.stamp;
  const core::LaserScan scan = core::drivers::ToLaserScan(read.frame, session_.spec, read.stamp, options_.frame_id);
  scan_pub_.publish(ToRosScan(scan));
  rate_->tick();
  // The scan leaves the sensor once its last step is measured; the TM round trip bounds the link.
  const double expected_arrival = read.stamp + scan.ranges.size() * scan.time_increment + session_.best_round_trip;
  std::lock_guard<std::mutex> lock(stats_mutex_);
  ++stats_.scans_published;
  if (read.received > expected_arrival + options_.late_margin) ++stats_.late_scans;
}

void LrfDriver::Reconnect() {
  const auto started = std::chrono::steady_clock::now();
  double wait = options_.reconnect_min;
  if (stream_) stream_->Close();
  while (!stop_) {
    // Wait in short slices so shutdown is never held up by the back-off.
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait);
    while (!stop_ && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (stop_) return;
    const core::Status connected = Connect();
    if (connected.ok()) {
      // Recovery ends with the first scan; wait for it here so the time measured includes it.
      const ScanRead first = client_->ReadScan(options_.scan_timeout);
      const double recovery = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
      {
        std::lock_guard<std::mutex> lock(stats_mutex_);
        ++stats_.reconnects;
        stats_.connected = true;
        stats_.last_recovery = recovery;
      }
      ROS_INFO_STREAM("lrf_driver: reconnected to " << stream_->Describe() << " after " << recovery << " s");
      Handle(first);
      return;
    }
    {
      std::lock_guard<std::mutex> lock(stats_mutex_);
      ++stats_.failed_attempts;
      stats_.last_problem = connected.message();
    }
    ROS_WARN_STREAM_THROTTLE(5.0, "lrf_driver: reconnection failed: " << connected.message());
    wait = std::min(wait * 2.0, options_.reconnect_max);
  }
}

void LrfDriver::Diagnose(diagnostic_updater::DiagnosticStatusWrapper& status) {
  const LrfStats s = stats();
  if (!s.connected) {
    status.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "disconnected: " + s.last_problem);
  } else if (s.checksum_errors + s.truncated_scans + s.malformed_frames + s.error_statuses > 0) {
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN, "scanning; damaged frames were dropped");
  } else {
    status.summary(diagnostic_msgs::DiagnosticStatus::OK, "scanning");
  }
  status.add("model", session_.spec.model);
  status.add("beams", session_.command.Beams());
  status.add("scans published", s.scans_published);
  status.add("checksum errors", s.checksum_errors);
  status.add("truncated scans", s.truncated_scans);
  status.add("malformed frames", s.malformed_frames);
  status.add("error statuses", s.error_statuses);
  status.add("late scans", s.late_scans);
  status.add("non-monotonic stamps", s.non_monotonic);
  status.add("reconnects", s.reconnects);
  status.add("failed reconnection attempts", s.failed_attempts);
  status.add("last outage s", s.last_recovery);
  status.add("TM round trip ms", session_.best_round_trip * 1000.0);
  status.add("last problem", s.last_problem);
}

}  // namespace sar_slam::ros_bridge
