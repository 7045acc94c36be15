#include "sar_slam/ros/bag_scan_reader.h"

#include "sar_slam/core/sensors/scan_gate.h"

#include "sar_slam/ros/msg_conversion.h"
#include "sar_slam/ros/node_constants.h"
#include "sar_slam/ros/tf_bridge.h"

#include <rosbag/view.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2_msgs/TFMessage.h>

#include <filesystem>
#include <system_error>
#include <vector>

namespace sar_slam::ros_bridge {

core::Status BagScanReader::Open(const BagScanOptions& options) {
  options_ = options;
  if (options_.scan_topic.empty()) options_.scan_topic = kScanTopic;
  if (options_.odom_frame.empty()) options_.odom_frame = kOdomFrame;
  if (options_.base_frame.empty()) options_.base_frame = kBaseFrame;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(options_.bag, ec)) {
    return core::Status::Error("cannot read bag '" + options_.bag + "': " +
                               (std::filesystem::exists(options_.bag, ec) ? "not a file" : "no such file"));
  }
  try {
    bag_.open(options_.bag, rosbag::bagmode::Read);
  } catch (const rosbag::BagException& e) {
    return core::Status::Error("cannot read bag '" + options_.bag + "': " + e.what() +
                               " (a recording that was cut off can be repaired with 'rosbag reindex')");
  }
  try {
    rosbag::View tf_view(bag_, rosbag::TopicQuery(std::vector<std::string>{kTfTopic, kTfStaticTopic}));
    const ros::Duration span = tf_view.size() > 0 ? tf_view.getEndTime() - tf_view.getBeginTime() : ros::Duration(0);
    buffer_ = std::make_unique<tf2::BufferCore>(span + ros::Duration(10.0));
    for (const rosbag::MessageInstance& m : tf_view) {
      const tf2_msgs::TFMessage::ConstPtr tf = m.instantiate<tf2_msgs::TFMessage>();
      if (!tf) continue;
      const bool is_static = m.getTopic() == kTfStaticTopic;
      for (const geometry_msgs::TransformStamped& t : tf->transforms) {
        ++counts_.tf_messages;
        if (!buffer_->setTransform(t, "bag", is_static)) ++counts_.tf_rejected;
      }
    }
    scan_messages_ = rosbag::View(bag_, rosbag::TopicQuery(options_.scan_topic)).size();
  } catch (const rosbag::BagException& e) {
    return core::Status::Error("bag '" + options_.bag + "' is damaged: " + e.what());
  }
  if (scan_messages_ == 0) {
    return core::Status::Error("bag '" + options_.bag + "' has no messages on " + options_.scan_topic +
                               " (is the scan topic right? pass --scan-topic)");
  }
  return core::Status::Ok();
}

core::Status BagScanReader::ForEach(const std::function<bool(core::ScanInput&)>& consume, std::size_t max_used,
                                    const std::function<void(std::size_t)>& on_read) {
  if (!buffer_) return core::Status::Error("BagScanReader::ForEach before a successful Open");
  const TfBridge tf(*buffer_);
  core::ScanGate gate;
  auto drop = [this](const std::string& reason) { ++counts_.dropped[reason]; };
  try {
    rosbag::View scan_view(bag_, rosbag::TopicQuery(options_.scan_topic));
    for (const rosbag::MessageInstance& m : scan_view) {
      if (max_used != 0 && counts_.scans_used >= max_used) break;
      ++counts_.scans_read;
      if (on_read) on_read(counts_.scans_read);
      const sensor_msgs::LaserScan::ConstPtr msg = m.instantiate<sensor_msgs::LaserScan>();
      if (!msg) {
        drop("not_a_laser_scan");
        continue;
      }
      core::ScanInput input;
      input.scan = FromRosScan(*msg);
      const core::ScanVerdict verdict = gate.Check(input.scan);
      if (verdict != core::ScanVerdict::kAccepted) {
        drop(core::ToString(verdict));
        continue;
      }
      // Offline, the whole odometry is in the buffer: interpolate or refuse, never hold or extrapolate.
      const Pose2DLookup odom = tf.LookupPose2D(options_.odom_frame, options_.base_frame, msg->header.stamp);
      if (!odom.ok()) {
        drop(std::string("no_odometry_at_stamp: ") + ToString(odom.failure));
        continue;
      }
      const Pose2DLookup mount = tf.LookupPose2D(options_.base_frame, msg->header.frame_id, ros::Time(0));
      if (!mount.ok()) {
        drop(std::string("no_laser_mount_transform: ") + ToString(mount.failure));
        continue;
      }
      const LaserPlane plane = ClassifyLaserPlane(mount.tilt);
      if (plane == LaserPlane::kTilted) {
        drop("laser_plane_tilted");
        continue;
      }
      if (plane == LaserPlane::kUpsideDown) core::MirrorBeamAngles(&input.scan);
      const core::ScanVerdict odometry = gate.CheckOdometry(input.scan.stamp, *odom.pose, &input.odom_pose);
      if (odometry != core::ScanVerdict::kAccepted) {
        drop(core::ToString(odometry));
        continue;
      }
      input.odom_correction = gate.odometry_correction();
      input.laser_mount = *mount.pose;
      const double stamp = input.scan.stamp;  // the consumer may move the input away
      const core::Pose2D odom_used = input.odom_pose;
      if (!consume(input)) {
        drop("rejected_by_pipeline");
        continue;
      }
      gate.MarkUsed(stamp, odom_used);
      ++counts_.scans_used;
    }
  } catch (const rosbag::BagException& e) {
    return core::Status::Error("bag '" + options_.bag + "' is damaged: " + e.what());
  }
  return core::Status::Ok();
}

}  // namespace sar_slam::ros_bridge
