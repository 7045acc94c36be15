#include "sar_slam/ros/bag_writer.h"

#include "sar_slam/ros/msg_conversion.h"

#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/message_traits.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2_msgs/TFMessage.h>

#include <boost/make_shared.hpp>

#include <cmath>
#include <set>

namespace sar_slam::ros_bridge {

std::string BagWriterOptions::Validate() const {
  const std::pair<const char*, const std::string*> names[] = {
      {"scan_topic", &scan_topic},         {"odom_topic", &odom_topic},
      {"tf_topic", &tf_topic},             {"tf_static_topic", &tf_static_topic},
      {"ground_truth_topic", &ground_truth_topic}, {"odom_frame", &odom_frame},
      {"base_frame", &base_frame},         {"laser_frame", &laser_frame},
      {"ground_truth_frame", &ground_truth_frame}};
  for (const auto& [name, value] : names) {
    if (value->empty()) return std::string(name) + " must not be empty";
  }
  const std::set<std::string> topics = {scan_topic, odom_topic, tf_topic, tf_static_topic, ground_truth_topic};
  if (topics.size() != 5) return "scan, odom, tf, tf_static and ground-truth topics must be five different names";
  if (odom_frame == base_frame) return "odom_frame and base_frame must differ";
  if (laser_frame == base_frame) return "laser_frame and base_frame must differ";
  return "";
}

const char* WriteResultName(WriteResult result) {
  switch (result) {
    case WriteResult::kWritten:
      return "written";
    case WriteResult::kBadStamp:
      return "bad stamp";
    case WriteResult::kDuplicate:
      return "duplicate stamp";
    case WriteResult::kBackwards:
      return "stamp goes backwards";
  }
  return "unknown";
}

BagWriter::BagWriter(const std::string& path, const BagWriterOptions& options) : options_(options) {
  const std::string invalid = options_.Validate();
  if (!invalid.empty()) throw BagWriterError("bag writer options: " + invalid);
  try {
    bag_.open(path, rosbag::bagmode::Write);
  } catch (const rosbag::BagException& error) {
    throw BagWriterError("cannot create bag '" + path + "': " + error.what());
  }
  open_ = true;
}

BagWriter::~BagWriter() {
  try {
    Close();
  } catch (const std::exception&) {
    // A destructor must not throw; Close() called explicitly reports the same failure.
  }
}

void BagWriter::AddStaticTransform(const std::string& parent, const std::string& child,
                                   const core::Pose2D& child_in_parent) {
  if (statics_written_) {
    throw BagWriterError("static transform " + parent + " -> " + child +
                         " declared after the first message: declare every static transform before writing");
  }
  if (parent.empty() || child.empty() || parent == child) {
    throw BagWriterError("a static transform needs two different, non-empty frame names");
  }
  statics_.push_back({parent, child, child_in_parent, std::nullopt});
}

void BagWriter::AddStaticTransform(const std::string& parent, const std::string& child,
                                   const Eigen::Isometry3d& child_in_parent) {
  AddStaticTransform(parent, child, core::Pose2D());
  statics_.back().full = child_in_parent;
}

void BagWriter::SetLaserMount(const core::Pose2D& mount) {
  AddStaticTransform(options_.base_frame, options_.laser_frame, mount);
}

std::optional<ros::Time> BagWriter::RosStamp(double stamp) {
  if (!std::isfinite(stamp) || stamp <= 0.0) return std::nullopt;
  try {
    const ros::Time time = ToRosTime(stamp);
    // rosbag refuses times below ros::TIME_MIN (1 ns).
    if (time < ros::TIME_MIN) return std::nullopt;
    return time;
  } catch (const std::out_of_range&) {
    return std::nullopt;
  }
}

WriteResult BagWriter::Check(const std::vector<std::string>& topics, const std::optional<ros::Time>& time) {
  WriteResult result = WriteResult::kWritten;
  if (!time) {
    result = WriteResult::kBadStamp;
  } else {
    for (const std::string& topic : topics) {
      const auto last = last_time_.find(topic);
      if (last == last_time_.end()) continue;
      if (*time < last->second) {
        result = WriteResult::kBackwards;
        break;
      }
      if (*time == last->second) result = WriteResult::kDuplicate;
    }
  }
  if (result != WriteResult::kWritten) {
    for (const std::string& topic : topics) ++stats_[topic].refused[result];
  }
  return result;
}

void BagWriter::Record(const std::string& topic, const ros::Time& time) {
  TopicStats& stats = stats_[topic];
  if (stats.written == 0) stats.first_stamp = FromRosTime(time);
  stats.last_stamp = FromRosTime(time);
  ++stats.written;
  last_time_[topic] = time;
}

void BagWriter::EnsureOpen() const {
  if (!open_) throw BagWriterError("the bag is closed: nothing more can be written");
}

void BagWriter::WriteStaticTransforms(const ros::Time& time) {
  if (statics_written_) return;
  statics_written_ = true;
  if (statics_.empty()) return;
  tf2_msgs::TFMessage message;
  for (const StaticTransform& transform : statics_) {
    message.transforms.push_back(
        ToRosTransformStamped(transform.pose, FromRosTime(time), transform.parent, transform.child));
    if (transform.full) {
      geometry_msgs::Transform& t = message.transforms.back().transform;
      const Eigen::Quaterniond q(transform.full->rotation());
      t.translation.x = transform.full->translation().x();
      t.translation.y = transform.full->translation().y();
      t.translation.z = transform.full->translation().z();
      t.rotation.x = q.x();
      t.rotation.y = q.y();
      t.rotation.z = q.z();
      t.rotation.w = q.w();
    }
  }
  // The connection header of a latched publisher (what `rosbag record` stores for /tf_static), so
  // `rosbag play` advertises the topic latched and late subscribers still get the transforms.
  auto header = boost::make_shared<ros::M_string>();
  (*header)["callerid"] = "/sar_slam_bag_writer";
  (*header)["topic"] = options_.tf_static_topic;
  (*header)["type"] = ros::message_traits::datatype<tf2_msgs::TFMessage>();
  (*header)["md5sum"] = ros::message_traits::md5sum<tf2_msgs::TFMessage>();
  (*header)["message_definition"] = ros::message_traits::definition<tf2_msgs::TFMessage>();
  (*header)["latching"] = "1";
  bag_.write(options_.tf_static_topic, time, message, header);
  Record(options_.tf_static_topic, time);
}

WriteResult BagWriter::WriteScan(const core::LaserScan& scan, const std::string& topic) {
  EnsureOpen();
  const std::string& name = topic.empty() ? options_.scan_topic : topic;
  const std::optional<ros::Time> time = RosStamp(scan.stamp);
  const WriteResult result = Check({name}, time);
  if (result != WriteResult::kWritten) return result;
  sensor_msgs::LaserScan message = ToRosScan(scan);
  message.header.stamp = *time;
  if (message.header.frame_id.empty()) message.header.frame_id = options_.laser_frame;
  try {
    WriteStaticTransforms(*time);
    bag_.write(name, *time, message);
  } catch (const rosbag::BagException& error) {
    throw BagWriterError("writing " + name + " failed: " + error.what());
  }
  Record(name, *time);
  return result;
}

Eigen::Vector3d BagWriter::TwistSince(const std::optional<std::pair<double, core::Pose2D>>& previous, double stamp,
                                      const core::Pose2D& pose) const {
  if (!previous || !(stamp > previous->first)) return Eigen::Vector3d::Zero();
  // The step in the previous base frame over the elapsed time: a first-order body velocity.
  const core::Pose2D step = core::Between(previous->second, pose);
  return step.vector() / (stamp - previous->first);
}

WriteResult BagWriter::WriteOdometry(double stamp, const core::Pose2D& pose,
                                     const std::optional<Eigen::Vector3d>& twist) {
  EnsureOpen();
  const std::optional<ros::Time> time = RosStamp(stamp);
  const WriteResult result = Check({options_.odom_topic, options_.tf_topic}, time);
  if (result != WriteResult::kWritten) return result;
  Odometry2D odometry;
  odometry.stamp = FromRosTime(*time);
  odometry.frame_id = options_.odom_frame;
  odometry.child_frame_id = options_.base_frame;
  odometry.pose = pose;
  odometry.twist = twist ? *twist : TwistSince(last_odometry_, odometry.stamp, pose);
  nav_msgs::Odometry message = ToRosOdometry(odometry);
  message.header.stamp = *time;
  tf2_msgs::TFMessage tf;
  tf.transforms.push_back(ToRosTransformStamped(pose, odometry.stamp, options_.odom_frame, options_.base_frame));
  tf.transforms.back().header.stamp = *time;
  try {
    WriteStaticTransforms(*time);
    bag_.write(options_.tf_topic, *time, tf);
    bag_.write(options_.odom_topic, *time, message);
  } catch (const rosbag::BagException& error) {
    throw BagWriterError("writing odometry failed: " + std::string(error.what()));
  }
  Record(options_.tf_topic, *time);
  Record(options_.odom_topic, *time);
  last_odometry_ = std::make_pair(odometry.stamp, pose);
  return result;
}

WriteResult BagWriter::WriteGroundTruth(double stamp, const core::Pose2D& pose) {
  EnsureOpen();
  const std::optional<ros::Time> time = RosStamp(stamp);
  const WriteResult result = Check({options_.ground_truth_topic}, time);
  if (result != WriteResult::kWritten) return result;
  Odometry2D truth;
  truth.stamp = FromRosTime(*time);
  truth.frame_id = options_.ground_truth_frame;
  truth.child_frame_id = options_.base_frame;
  truth.pose = pose;
  truth.twist = TwistSince(last_ground_truth_, truth.stamp, pose);
  nav_msgs::Odometry message = ToRosOdometry(truth);
  message.header.stamp = *time;
  try {
    WriteStaticTransforms(*time);
    bag_.write(options_.ground_truth_topic, *time, message);
  } catch (const rosbag::BagException& error) {
    throw BagWriterError("writing ground truth failed: " + std::string(error.what()));
  }
  Record(options_.ground_truth_topic, *time);
  last_ground_truth_ = std::make_pair(truth.stamp, pose);
  return result;
}

void BagWriter::Close() {
  if (!open_) return;
  open_ = false;
  try {
    // A bag of static transforms only still carries them, stamped at the earliest valid time.
    if (!statics_written_ && !statics_.empty()) WriteStaticTransforms(ros::TIME_MIN);
    bag_.close();
  } catch (const rosbag::BagException& error) {
    throw BagWriterError(std::string("closing the bag failed: ") + error.what());
  }
}

}  // namespace sar_slam::ros_bridge
