#include "sar_slam/ros/stereo_driver.h"

#include "sar_slam/ros/node_constants.h"

#include <camera_calibration_parsers/parse.h>
#include <cv_bridge/cv_bridge.h>

#include <algorithm>
#include <chrono>
#include <fstream>

namespace sar_slam::ros_bridge {

core::Result<sensor_msgs::CameraInfo> ReadCalibrationUrl(const std::string& url) {
  const std::string scheme = "file://";
  if (url.rfind(scheme, 0) != 0) return core::Status::Error("calibration URL '" + url + "' is not file:///path.yaml");
  const std::string path = url.substr(scheme.size());
  std::string name;
  sensor_msgs::CameraInfo info;
  if (!std::ifstream(path).good()) return core::Status::Error("calibration file " + path + " does not exist or is unreadable");
  if (!camera_calibration_parsers::readCalibration(path, name, info)) {
    return core::Status::Error("calibration file " + path + " is not a camera_info YAML (stereo_calibrate writes them)");
  }
  if (info.K[0] == 0.0) return core::Status::Error("calibration file " + path + " has no camera matrix");
  return info;
}

StereoDriver::StereoDriver(ros::NodeHandle nh, ros::NodeHandle private_nh, core::drivers::StereoDriverOptions options)
    : options_(std::move(options)),
      left_nh_(nh, "stereo/left"),
      right_nh_(nh, "stereo/right"),
      left_info_(left_nh_, "left"),
      right_info_(right_nh_, "right"),
      it_(nh),
      updater_(nh, private_nh) {
  updater_.setHardwareID("stereo " + options_.left + " | " + options_.right);
  updater_.add("stereo pair", this, &StereoDriver::Diagnose);
}

StereoDriver::~StereoDriver() { Shutdown(); }

core::Status StereoDriver::Start() {
  core::Status status;
  for (auto [info, url, side] : {std::tuple{&left_info_, options_.left_camera_info_url, "left"},
                                 std::tuple{&right_info_, options_.right_camera_info_url, "right"}}) {
    const core::Result<sensor_msgs::CameraInfo> read = ReadCalibrationUrl(url);
    if (!read.ok()) {
      status.Add(std::string(side) + "_camera_info_url: " + read.error());
    } else if (!info->validateURL(url) || !info->loadCameraInfo(url) || !info->isCalibrated()) {
      status.Add("cannot load the " + std::string(side) + " calibration from " + url +
                 ": check that the file exists and is a camera_info YAML (stereo_calibrate writes them)");
    }
  }
  if (!status.ok()) return status;
  source_ = core::drivers::MakeStereoSource(options_);
  const core::Status opened = source_->Open();
  if (!opened.ok()) return opened;
  left_pub_ = it_.advertiseCamera(kStereoLeftImageTopic, kImageQueueSize);
  right_pub_ = it_.advertiseCamera(kStereoRightImageTopic, kImageQueueSize);
  ROS_INFO_STREAM("stereo_driver: " << source_->Describe() << " at " << options_.rate << " Hz");
  last_report_ = ros::WallTime::now().toSec();
  diagnostics_timer_ = ros::NodeHandle().createWallTimer(ros::WallDuration(0.5), [this](const ros::WallTimerEvent&) {
    updater_.update();
  });
  grabber_ = std::thread([this] { GrabLoop(); });
  return core::Status::Ok();
}

void StereoDriver::Shutdown() {
  stop_ = true;
  if (grabber_.joinable()) grabber_.join();
  diagnostics_timer_.stop();
}

StereoStats StereoDriver::stats() const {
  std::lock_guard<std::mutex> lock(stats_mutex_);
  return stats_;
}

bool StereoDriver::Publish(const core::drivers::StereoFrame& frame) {
  const sensor_msgs::CameraInfo left_info = left_info_.getCameraInfo();
  const sensor_msgs::CameraInfo right_info = right_info_.getCameraInfo();
  if (static_cast<int>(left_info.width) != frame.left.cols || static_cast<int>(left_info.height) != frame.left.rows) {
    std::lock_guard<std::mutex> lock(stats_mutex_);
    ++stats_.dropped_frames;
    stats_.last_problem = "images are " + std::to_string(frame.left.cols) + "x" + std::to_string(frame.left.rows) +
                          " but the calibration is " + std::to_string(left_info.width) + "x" +
                          std::to_string(left_info.height) + ": set width/height or recalibrate";
    ROS_ERROR_STREAM_THROTTLE(5.0, "stereo_driver: " << stats_.last_problem);
    return false;
  }
  // One stamp for the pair: stereo matching pairs images by equal stamps (message_filters
  // ExactTime), and the skew between the two grabs is reported in the diagnostics instead.
  std_msgs::Header header;
  header.stamp = ros::Time::now();
  header.frame_id = options_.left_frame_id;
  sensor_msgs::ImagePtr left = cv_bridge::CvImage(header, "bgr8", frame.left).toImageMsg();
  header.frame_id = options_.right_frame_id;
  sensor_msgs::ImagePtr right = cv_bridge::CvImage(header, "bgr8", frame.right).toImageMsg();
  sensor_msgs::CameraInfo li = left_info, ri = right_info;
  li.header = left->header;
  ri.header = right->header;
  left_pub_.publish(*left, li);
  right_pub_.publish(*right, ri);
  std::lock_guard<std::mutex> lock(stats_mutex_);
  ++stats_.pairs_published;
  stats_.last_skew = frame.skew;
  stats_.max_skew = std::max(stats_.max_skew, frame.skew);
  return true;
}

void StereoDriver::GrabLoop() {
  const bool paced = options_.source == "folders";  // cameras pace themselves
  const auto period = std::chrono::duration<double>(1.0 / options_.rate);
  auto next = std::chrono::steady_clock::now();
  double wait = 0.1;
  while (!stop_) {
    if (paced) {
      next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
      std::this_thread::sleep_until(next);
    }
    core::Result<core::drivers::StereoFrame> frame = source_->Grab();
    if (frame.ok()) {
      Publish(frame.value());
      wait = 0.1;
      continue;
    }
    {
      std::lock_guard<std::mutex> lock(stats_mutex_);
      ++stats_.dropped_frames;
      stats_.last_problem = frame.error();
    }
    ROS_WARN_STREAM_THROTTLE(5.0, "stereo_driver: " << frame.error());
    if (paced && !options_.loop) break;  // the folders are played out
    // A camera that stops delivering is reopened, with a growing wait.
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait);
    while (!stop_ && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (source_->Open().ok()) {
      std::lock_guard<std::mutex> lock(stats_mutex_);
      ++stats_.reconnects;
    }
    wait = std::min(wait * 2.0, options_.reconnect_max);
    next = std::chrono::steady_clock::now();
  }
}

void StereoDriver::Diagnose(diagnostic_updater::DiagnosticStatusWrapper& status) {
  const double now = ros::WallTime::now().toSec();
  StereoStats s;
  {
    std::lock_guard<std::mutex> lock(stats_mutex_);
    if (now > last_report_) stats_.fps = (stats_.pairs_published - pairs_at_last_report_) / (now - last_report_);
    pairs_at_last_report_ = stats_.pairs_published;
    last_report_ = now;
    s = stats_;
  }
  if (s.fps < 0.5 * options_.rate) {
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN, "pairs arrive at " + std::to_string(s.fps) + " Hz");
  } else {
    status.summary(diagnostic_msgs::DiagnosticStatus::OK, "streaming");
  }
  status.add("source", source_ ? source_->Describe() : "");
  status.add("fps", s.fps);
  status.add("pairs published", s.pairs_published);
  status.add("dropped frames", s.dropped_frames);
  status.add("reconnects", s.reconnects);
  status.add("last pair skew ms", s.last_skew * 1000.0);
  status.add("max pair skew ms", s.max_skew * 1000.0);
  status.add("last problem", s.last_problem);
}

}  // namespace sar_slam::ros_bridge
