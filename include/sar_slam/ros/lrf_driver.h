// The lrf_driver node's body: a Hokuyo SCIP 2.0 laser (serial or TCP) published as
// sensor_msgs/LaserScan, with reconnection and diagnostics.
//
// Threads: the SCIP session blocks on the device (with timeouts), so it runs in one reader thread
// that owns the stream and the client and publishes scans itself (ros::Publisher::publish is
// thread-safe); the ROS spinner only runs the diagnostics timer, so no callback ever waits for
// the device. The counters the two share are guarded by stats_mutex_.
#pragma once

#include "sar_slam/core/drivers/lrf.h"

#include <diagnostic_updater/diagnostic_updater.h>
#include <diagnostic_updater/publisher.h>
#include <ros/ros.h>

#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

namespace sar_slam::ros_bridge {

/// Counts the diagnostics report. Reset never: they cover the node's life.
struct LrfStats {
  std::size_t scans_published = 0;
  std::size_t checksum_errors = 0;   ///< scans dropped for a failed status or block checksum
  std::size_t truncated_scans = 0;   ///< scans dropped for missing data
  std::size_t malformed_frames = 0;  ///< bytes that were no response (garbage, damaged echoes)
  std::size_t error_statuses = 0;
  std::size_t late_scans = 0;        ///< published, but arrived late_margin after their expected time
  std::size_t non_monotonic = 0;     ///< dropped: stamp not after the previous one
  std::size_t reconnects = 0;        ///< successful re-starts after the device went away
  std::size_t failed_attempts = 0;   ///< reconnection attempts that failed
  bool connected = false;
  double last_recovery = 0.0;        ///< s from losing the device to the first scan after it came back
  std::string last_problem;
};

class LrfDriver {
 public:
  LrfDriver(ros::NodeHandle nh, ros::NodeHandle private_nh, core::drivers::LrfDriverOptions options);
  ~LrfDriver();
  LrfDriver(const LrfDriver&) = delete;
  LrfDriver& operator=(const LrfDriver&) = delete;

  /// Connects and starts scanning once, synchronously: a failure here is a configuration problem
  /// (no such port, wrong baud, not a SCIP device) and the node should exit with the message.
  /// On success the reader thread starts.
  core::Status Start();
  /// Stops the reader thread and the sensor (QT, RS).
  void Shutdown();

  LrfStats stats() const;

 private:
  core::Status Connect();
  void ReaderLoop();
  void Handle(const core::drivers::ScanRead& read);
  void Reconnect();
  void Diagnose(diagnostic_updater::DiagnosticStatusWrapper& status);

  core::drivers::LrfDriverOptions options_;
  ros::Publisher scan_pub_;
  diagnostic_updater::Updater updater_;
  std::unique_ptr<diagnostic_updater::HeaderlessTopicDiagnostic> rate_;
  double min_rate_ = 9.0;   ///< Hz, the scan rate band the diagnostics accept: PP's rate -+ 10 %,
  double max_rate_ = 11.0;  ///< written before the reader thread starts
  ros::WallTimer diagnostics_timer_;

  // Owned by the reader thread once it runs (Start touches them before it exists).
  std::unique_ptr<core::drivers::ByteStream> stream_;
  std::unique_ptr<core::drivers::ScipClient> client_;
  core::drivers::SessionInfo session_;
  double last_stamp_ = 0.0;

  std::atomic<bool> stop_{false};
  std::thread reader_;

  mutable std::mutex stats_mutex_;  ///< guards stats_
  LrfStats stats_;
};

}  // namespace sar_slam::ros_bridge
