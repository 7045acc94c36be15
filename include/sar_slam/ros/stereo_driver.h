// The stereo_driver node's body: image pairs from a StereoSource (two cameras, a side-by-side
// camera or two image folders) published on /stereo/{left,right}/image_raw through
// image_transport, each with the CameraInfo of its calibration (camera_info_manager URL), both
// images of a pair stamped together.
//
// Threads: grabbing from a camera blocks until its next frame, so one grabber thread owns the
// source and publishes (image_transport publishers are thread-safe); the spinner runs the
// diagnostics timer and camera_info_manager's set_camera_info services. stats_mutex_ guards stats_.
#pragma once

#include "sar_slam/core/drivers/stereo_source.h"

#include <camera_info_manager/camera_info_manager.h>
#include <diagnostic_updater/diagnostic_updater.h>
#include <image_transport/image_transport.h>
#include <ros/ros.h>

#include <atomic>
#include <memory>
#include <mutex>
#include <thread>

namespace sar_slam::ros_bridge {

/// Reads a camera_info_manager URL of a local file (file:///path.yaml or .ini) without a ROS
/// master, so a driver can refuse a bad calibration before it advertises anything.
/// @return the calibration, or what is wrong: not a file:// URL, a missing or unparsable file, an
///         uncalibrated (all-zero) camera matrix.
core::Result<sensor_msgs::CameraInfo> ReadCalibrationUrl(const std::string& url);

struct StereoStats {
  std::size_t pairs_published = 0;
  std::size_t dropped_frames = 0;   ///< grabs that failed
  std::size_t reconnects = 0;
  double max_skew = 0.0;            ///< s, largest left/right grab interval seen
  double last_skew = 0.0;
  double fps = 0.0;                 ///< pairs per second over the last diagnostics period
  std::string last_problem;
};

class StereoDriver {
 public:
  StereoDriver(ros::NodeHandle nh, ros::NodeHandle private_nh, core::drivers::StereoDriverOptions options);
  ~StereoDriver();
  StereoDriver(const StereoDriver&) = delete;
  StereoDriver& operator=(const StereoDriver&) = delete;

  /// Loads both calibrations and opens the source; a failure is a configuration problem (an
  /// unreadable calibration, a missing folder or device) and the node should exit with it.
  core::Status Start();
  void Shutdown();
  StereoStats stats() const;

 private:
  void GrabLoop();
  bool Publish(const core::drivers::StereoFrame& frame);
  void Diagnose(diagnostic_updater::DiagnosticStatusWrapper& status);

  core::drivers::StereoDriverOptions options_;
  ros::NodeHandle left_nh_, right_nh_;
  camera_info_manager::CameraInfoManager left_info_, right_info_;
  image_transport::ImageTransport it_;
  image_transport::CameraPublisher left_pub_, right_pub_;
  diagnostic_updater::Updater updater_;
  ros::WallTimer diagnostics_timer_;

  std::unique_ptr<core::drivers::StereoSource> source_;  ///< the grabber thread's once it runs
  std::atomic<bool> stop_{false};
  std::thread grabber_;

  mutable std::mutex stats_mutex_;  ///< guards stats_ and pairs_at_last_report_
  StereoStats stats_;
  std::size_t pairs_at_last_report_ = 0;
  double last_report_ = 0.0;
};

}  // namespace sar_slam::ros_bridge
