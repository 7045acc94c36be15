#include "sar_slam/ros/tf_bridge.h"

#include "sar_slam/ros/msg_conversion.h"

#include <tf2/exceptions.h>

#include <algorithm>
#include <numeric>
#include <sstream>
#include <utility>

namespace sar_slam::ros_bridge {
namespace {

// tf2 stores frame ids without a leading slash (setTransform strips it) but refuses one in a
// lookup; sensor drivers still stamp "/laser" (tf1 style), so both spellings are accepted here.
std::string StripSlash(const std::string& frame) {
  return !frame.empty() && frame.front() == '/' ? frame.substr(1) : frame;
}

// ros::Time and ros::Duration print as sec.nsec exactly ("20.100000001"): no rounding to hide a
// one-nanosecond refusal.
template <typename T>
std::string Seconds(const T& time) {
  std::ostringstream out;
  out << time;
  return out.str();
}

Pose2DLookup Failure(TfFailure failure, std::string error) {
  Pose2DLookup lookup;
  lookup.failure = failure;
  lookup.error = std::move(error);
  return lookup;
}

}  // namespace

const char* ToString(TfFailure failure) {
  switch (failure) {
    case TfFailure::kNone: return "none";
    case TfFailure::kInvalidFrame: return "invalid_frame";
    case TfFailure::kUnknownFrame: return "unknown_frame";
    case TfFailure::kNoPath: return "no_path";
    case TfFailure::kTooOld: return "too_old";
    case TfFailure::kFuture: return "future";
    case TfFailure::kInvalidTransform: return "invalid_transform";
  }
  return "unknown";
}

std::uint64_t TfLookupCounts::TotalFailures() const {
  return std::accumulate(failures.begin(), failures.end(), std::uint64_t{0});
}

TfBridge::TfBridge(const tf2::BufferCore& buffer) : buffer_(buffer) {}

TfBridge::TfBridge(const tf2_ros::Buffer& buffer) : buffer_(buffer), ros_buffer_(&buffer) {}

Pose2DLookup TfBridge::LookupPose2D(const std::string& target_frame, const std::string& source_frame,
                                    const ros::Time& stamp, const ros::Duration& max_age) const {
  const std::string target = StripSlash(target_frame);
  const std::string source = StripSlash(source_frame);
  const std::string pair = "'" + target + "' -> '" + source + "'";
  if (target.empty() || source.empty()) {
    return Record(Failure(TfFailure::kInvalidFrame, "tf lookup " + pair + ": a frame name is empty; check the " +
                                                        "frame parameters and the header.frame_id of the input"),
                  false);
  }
  for (const std::string& frame : {target, source}) {
    if (!buffer_._frameExists(frame)) {
      return Record(Failure(TfFailure::kUnknownFrame,
                            "tf lookup " + pair + ": frame '" + frame + "' is unknown to tf; is the node that " +
                                "publishes it running (robot_state_publisher, odometry, SLAM) and is the name right?"),
                    false);
    }
  }

  // The newest transform of the whole chain (tf2's latest common time): zero when every link is static.
  geometry_msgs::TransformStamped newest;
  try {
    newest = buffer_.lookupTransform(target, source, ros::Time(0));
  } catch (const tf2::ConnectivityException& e) {
    return Record(Failure(TfFailure::kNoPath, "tf lookup " + pair + ": the frames are not connected in one tf " +
                                                  "tree; a transform between them is missing (" + e.what() + ")"),
                  false);
  } catch (const tf2::TransformException& e) {
    return Record(Failure(TfFailure::kNoPath, "tf lookup " + pair + ": " + e.what()), false);
  }

  const ros::Time newest_stamp = newest.header.stamp;
  geometry_msgs::TransformStamped used = newest;
  bool held = false;
  if (!stamp.isZero() && !newest_stamp.isZero()) {
    if (stamp > newest_stamp) {
      const ros::Duration lag = stamp - newest_stamp;
      if (lag > max_age) {
        return Record(Failure(TfFailure::kFuture,
                              "tf lookup " + pair + " at " + Seconds(stamp) + " s: the newest transform is at " +
                                  Seconds(newest_stamp) + " s, " + Seconds(lag) + " s older, beyond max_age " +
                                  Seconds(max_age) + " s; its publisher is late or stopped (with a bag: is " +
                                  "/tf recorded and use_sim_time set?)"),
                      false);
      }
      held = true;
    } else {
      try {
        used = buffer_.lookupTransform(target, source, stamp);
      } catch (const tf2::ExtrapolationException& e) {
        // At or before the newest common stamp tf2 can only fail by lacking older data.
        return Record(Failure(TfFailure::kTooOld, "tf lookup " + pair + " at " + Seconds(stamp) +
                                                      " s: older than the transforms tf still keeps; the data " +
                                                      "arrived too late or the tf cache is too short (" +
                                                      e.what() + ")"),
                      false);
      } catch (const tf2::TransformException& e) {
        return Record(Failure(TfFailure::kNoPath, "tf lookup " + pair + ": " + e.what()), false);
      }
    }
  }

  std::string transform_error;
  const std::optional<core::Pose2D> pose = FromRosTransform(used.transform, &transform_error);
  if (!pose) {
    return Record(Failure(TfFailure::kInvalidTransform, "tf lookup " + pair + ": " + transform_error), false);
  }
  Pose2DLookup lookup;
  lookup.pose = *pose;
  lookup.transform_stamp = used.header.stamp;
  // The z component of the rotated z axis, 1 - 2 (x^2 + y^2) of the unit quaternion.
  const geometry_msgs::Quaternion& q = used.transform.rotation;
  const double norm2 = q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w;
  lookup.tilt = std::acos(std::clamp(1.0 - 2.0 * (q.x * q.x + q.y * q.y) / norm2, -1.0, 1.0));
  return Record(std::move(lookup), held);
}

LaserPlane ClassifyLaserPlane(double tilt) {
  if (tilt <= kMaxLaserTiltRadians) return LaserPlane::kLevel;
  if (tilt >= M_PI - kMaxLaserTiltRadians) return LaserPlane::kUpsideDown;
  return LaserPlane::kTilted;
}

Pose2DLookup TfBridge::WaitForPose2D(const std::string& target_frame, const std::string& source_frame,
                                     const ros::Time& stamp, const ros::Duration& timeout,
                                     const ros::Duration& max_age) const {
  // tf2_ros polls canTransform (every 1 % of the timeout) until the timeout, which only makes sense
  // when another thread fills the buffer; without one it logs an error and fails, so the wait is skipped.
  if (ros_buffer_ != nullptr && ros_buffer_->isUsingDedicatedThread() && !stamp.isZero() &&
      timeout > ros::Duration(0)) {
    ros_buffer_->canTransform(StripSlash(target_frame), StripSlash(source_frame), stamp, timeout);
  }
  return LookupPose2D(target_frame, source_frame, stamp, max_age);
}

TfLookupCounts TfBridge::counts() const {
  TfLookupCounts counts;
  counts.interpolated = interpolated_.load();
  counts.held = held_.load();
  for (std::size_t i = 0; i < kTfFailureKinds; ++i) counts.failures[i] = failures_[i].load();
  return counts;
}

void TfBridge::ResetCounts() {
  interpolated_.store(0);
  held_.store(0);
  for (auto& count : failures_) count.store(0);
}

Pose2DLookup TfBridge::Record(Pose2DLookup lookup, bool held) const {
  if (lookup.ok()) {
    (held ? held_ : interpolated_).fetch_add(1);
  } else {
    failures_[static_cast<std::size_t>(lookup.failure)].fetch_add(1);
  }
  return lookup;
}

}  // namespace sar_slam::ros_bridge
