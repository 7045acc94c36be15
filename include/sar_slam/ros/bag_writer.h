// Writes the sensor streams of a robot into a ROS 1 bag, the way a live robot would publish them:
// the one writer behind carmen_to_bag, dataset_to_bag and the simulator's recorder.
//
//   /scan               sensor_msgs/LaserScan   frame base_laser (or the scan's own frame_id)
//   /odom               nav_msgs/Odometry       odom -> base_link, twist in base_link
//   /tf                 tf2_msgs/TFMessage      odom -> base_link at every odometry stamp
//   /tf_static          tf2_msgs/TFMessage      base_link -> base_laser (the mount) and any other
//                                               static transform, once, latched (connection header
//                                               latching=1, so `rosbag play` re-latches it)
//   /ground_truth/odom  nav_msgs/Odometry       world -> base_link; never in tf (the robot's tf tree
//                                               must not know the truth)
// Names are options with REP-105 defaults (node_constants.h).
//
// Stamps: a bag's messages on one topic must have strictly increasing stamps (tf2 drops a repeated
// stamp with TF_REPEATED_DATA, and a replay that goes backwards in time makes tf clear its buffer).
// Each Write call therefore checks its stamp against the last one written on its topics and refuses
// a stamp that is not positive (ROS time 0 means "unset"), repeats, or goes backwards; it writes
// nothing then and counts the refusal per topic and reason. The caller decides what a refusal means
// for the rest of its record (carmen_to_bag drops the scan and its odometry together). Bag time =
// header stamp, so a replay delivers messages in stamp order.
#pragma once

#include "sar_slam/core/geometry/pose2d.h"
#include "sar_slam/core/sensors/laser_scan.h"
#include "sar_slam/ros/node_constants.h"

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <rosbag/bag.h>
#include <ros/time.h>

#include <cstddef>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace sar_slam::ros_bridge {

/// The bag cannot be created or written, or the writer is used out of order.
class BagWriterError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct BagWriterOptions {
  std::string scan_topic = kScanTopic;
  std::string odom_topic = kOdomTopic;
  std::string tf_topic = kTfTopic;
  std::string tf_static_topic = kTfStaticTopic;
  std::string ground_truth_topic = kGroundTruthOdomTopic;
  std::string odom_frame = kOdomFrame;
  std::string base_frame = kBaseFrame;
  std::string laser_frame = kLaserFrame;  ///< used for a scan whose frame_id is empty
  std::string ground_truth_frame = "world";

  /// "" when usable, else a sentence naming the empty or clashing name.
  std::string Validate() const;
};

/// Why a Write call wrote nothing.
enum class WriteResult {
  kWritten,
  kBadStamp,   ///< not positive, not finite, or beyond ros::Time's range
  kDuplicate,  ///< equal to the last stamp written on the topic
  kBackwards,  ///< earlier than the last stamp written on the topic
};

/// "written", "bad stamp", "duplicate stamp", "stamp goes backwards".
const char* WriteResultName(WriteResult result);

/// What one topic received.
struct TopicStats {
  std::size_t written = 0;
  double first_stamp = 0.0;
  double last_stamp = 0.0;
  std::map<WriteResult, std::size_t> refused;  ///< per reason; kWritten never appears
};

class BagWriter {
 public:
  /// Creates (truncates) the bag at `path`.
  /// @throws BagWriterError if options do not validate or the file cannot be created.
  BagWriter(const std::string& path, const BagWriterOptions& options = {});
  ~BagWriter();
  BagWriter(const BagWriter&) = delete;
  BagWriter& operator=(const BagWriter&) = delete;

  /// Declares a static transform (child in parent). All of them are written in one latched
  /// /tf_static message just before the first message of the bag, at its stamp.
  /// @throws BagWriterError after the first message was written, or on an empty frame name.
  void AddStaticTransform(const std::string& parent, const std::string& child, const core::Pose2D& child_in_parent);
  /// A static transform with height and full 3-D rotation (a camera's optical frame, REP-103).
  void AddStaticTransform(const std::string& parent, const std::string& child, const Eigen::Isometry3d& child_in_parent);
  /// AddStaticTransform(base_frame, laser_frame, mount).
  void SetLaserMount(const core::Pose2D& mount);

  /// Writes `scan` on `topic` (the scan topic when empty), in scan.frame_id (laser_frame when empty),
  /// stamped scan.stamp. @throws BagWriterError on a write failure.
  WriteResult WriteScan(const core::LaserScan& scan, const std::string& topic = "");

  /// Writes /odom and the odom -> base_link /tf at `stamp`. `twist` (vx, vy, wz in base_link) is
  /// taken from the data when it has one, else from the step since the previous odometry written
  /// (zero for the first). @throws BagWriterError on a write failure.
  WriteResult WriteOdometry(double stamp, const core::Pose2D& pose,
                            const std::optional<Eigen::Vector3d>& twist = std::nullopt);

  /// Writes the true base pose on the ground-truth topic (twist from the previous true pose).
  WriteResult WriteGroundTruth(double stamp, const core::Pose2D& pose);

  /// Writes any message (images, camera info, markers) on `topic` at `stamp`, with the same stamp
  /// checks as the other writers. The message's own header is the caller's.
  /// @throws BagWriterError on a write failure.
  template <typename Message>
  WriteResult WriteMessage(const std::string& topic, double stamp, const Message& message) {
    EnsureOpen();
    const std::optional<ros::Time> time = RosStamp(stamp);
    const WriteResult result = Check({topic}, time);
    if (result != WriteResult::kWritten) return result;
    try {
      WriteStaticTransforms(*time);
      bag_.write(topic, *time, message);
    } catch (const rosbag::BagException& error) {
      throw BagWriterError("writing " + topic + " failed: " + std::string(error.what()));
    }
    Record(topic, *time);
    return result;
  }

  /// Writes what is pending (the static transforms of a bag with no other message) and closes the
  /// bag. Called by the destructor when not called before; further writes throw.
  void Close();

  const std::map<std::string, TopicStats>& stats() const { return stats_; }
  const BagWriterOptions& options() const { return options_; }

 private:
  struct StaticTransform {
    std::string parent;
    std::string child;
    core::Pose2D pose;
    std::optional<Eigen::Isometry3d> full;  ///< set for a 3-D transform; `pose` is then unused
  };
  // ros::Time of `stamp`, or nullopt when it is not a valid positive ROS time.
  static std::optional<ros::Time> RosStamp(double stamp);
  // kWritten when `time` is after the last stamp of every topic in `topics`; counts refusals.
  WriteResult Check(const std::vector<std::string>& topics, const std::optional<ros::Time>& time);
  void Record(const std::string& topic, const ros::Time& time);
  void WriteStaticTransforms(const ros::Time& time);
  void EnsureOpen() const;
  Eigen::Vector3d TwistSince(const std::optional<std::pair<double, core::Pose2D>>& previous, double stamp,
                             const core::Pose2D& pose) const;

  BagWriterOptions options_;
  rosbag::Bag bag_;
  bool open_ = false;
  bool statics_written_ = false;
  std::vector<StaticTransform> statics_;
  std::map<std::string, ros::Time> last_time_;
  std::map<std::string, TopicStats> stats_;
  std::optional<std::pair<double, core::Pose2D>> last_odometry_;
  std::optional<std::pair<double, core::Pose2D>> last_ground_truth_;
};

}  // namespace sar_slam::ros_bridge
