// Planar tf lookups that say why they failed, refuse stale data and never stand in an identity for
// a missing transform (hector_slam's failure mode; see STYLE.md).
//
// A lookup at `stamp` returns the transform interpolated by tf2 when the buffer covers the stamp. When
// the newest transform of the chain is older than the stamp, it is used unchanged if it lags by at
// most `max_age` and refused otherwise: tf2 never extrapolates, and neither does this bridge
// (costmap_2d's getRobotPose with its transform_tolerance works the same way). A chain of static
// transforms only is valid at every stamp.
//
// The bridge reads a tf2::BufferCore, so tests fill one by hand without a roscore; in a node, pass
// the tf2_ros::Buffer that a tf2_ros::TransformListener fills, which also enables WaitForPose2D.
#pragma once

#include "sar_slam/core/geometry/pose2d.h"

#include <ros/duration.h>
#include <ros/time.h>
#include <tf2/buffer_core.h>
#include <tf2_ros/buffer.h>

#include <array>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

namespace sar_slam::ros_bridge {

/// Why a lookup gave no pose.
enum class TfFailure : std::uint8_t {
  kNone = 0,          ///< success
  kInvalidFrame,      ///< an empty frame name
  kUnknownFrame,      ///< tf has never received a transform for the frame
  kNoPath,            ///< both frames are known but not connected in one tree
  kTooOld,            ///< the stamp is older than the oldest transform tf keeps (its cache length)
  kFuture,            ///< the newest transform is older than the stamp by more than max_age
  kInvalidTransform,  ///< tf holds a transform whose rotation is not a unit quaternion
};
constexpr std::size_t kTfFailureKinds = 7;

/// "none", "invalid_frame", "unknown_frame", "no_path", "too_old", "future", "invalid_transform".
const char* ToString(TfFailure failure);

/// The result of one lookup: a pose, or the reason there is none.
struct Pose2DLookup {
  /// The source frame's pose in the target frame (maps source coordinates to target coordinates);
  /// set exactly when failure == kNone.
  std::optional<core::Pose2D> pose;
  TfFailure failure = TfFailure::kNone;
  /// What failed and what to check, for the operator; empty on success.
  std::string error;
  /// Stamp of the transform used: the requested stamp when interpolated, the newest stamp when it
  /// lagged within max_age, zero for a chain of static transforms.
  ros::Time transform_stamp;
  /// Angle (rad, [0, pi]) between the source frame's z axis and the target frame's: 0 when the
  /// source lies level in the target, pi when it is upside down. The planar pose keeps the heading
  /// of the source's x axis either way.
  double tilt = 0.0;

  bool ok() const { return pose.has_value(); }
};

/// How far a laser's scan plane may be tilted from base_link's (either way up) and still be mapped
/// as a plane: 5 deg makes a 5 m range 2 cm too long in the plane (slam_gmapping allows about 2.6).
constexpr double kMaxLaserTiltRadians = 5.0 * M_PI / 180.0;

/// What a laser's mount says about its scans (the tilt of a base_frame -> laser frame lookup).
enum class LaserPlane : std::uint8_t {
  kLevel,       ///< within kMaxLaserTiltRadians of level: the scans as they are
  kUpsideDown,  ///< within it of upside down: the beams sweep the other way (core::MirrorBeamAngles)
  kTilted,      ///< neither: not a planar laser for 2-D mapping; its scans are refused
};
LaserPlane ClassifyLaserPlane(double tilt);

/// Lookup counts since construction (or the last ResetCounts), for diagnostics.
struct TfLookupCounts {
  std::uint64_t interpolated = 0;  ///< successes at the requested stamp (or static chains)
  std::uint64_t held = 0;          ///< successes that used the newest transform within max_age
  std::array<std::uint64_t, kTfFailureKinds> failures{};  ///< indexed by TfFailure; [kNone] stays 0

  std::uint64_t failed(TfFailure failure) const { return failures[static_cast<std::size_t>(failure)]; }
  std::uint64_t TotalFailures() const;
};

class TfBridge {
 public:
  /// Reads `buffer`, which must outlive the bridge. WaitForPose2D does not wait with this one.
  explicit TfBridge(const tf2::BufferCore& buffer);
  /// Reads `buffer`, which must outlive the bridge; WaitForPose2D waits on it when it is filled by a
  /// listener thread (tf2_ros::TransformListener with spin_thread, isUsingDedicatedThread()).
  explicit TfBridge(const tf2_ros::Buffer& buffer);

  TfBridge(const TfBridge&) = delete;
  TfBridge& operator=(const TfBridge&) = delete;

  /// The pose of `source_frame` in `target_frame` at `stamp`, without waiting.
  /// @param target_frame, source_frame  tf frame names; a leading '/' (tf1 style) is dropped.
  /// @param stamp    the data's stamp; ros::Time(0) asks for the newest transform with no age check.
  /// @param max_age  how far the newest transform may lag `stamp` and still be used (>= 0).
  /// Thread-safe (tf2's buffer locks; the counts are atomic). Never throws on tf content.
  Pose2DLookup LookupPose2D(const std::string& target_frame, const std::string& source_frame,
                            const ros::Time& stamp, const ros::Duration& max_age = ros::Duration(0)) const;

  /// As LookupPose2D, after waiting up to `timeout` for tf to cover `stamp`
  /// (tf2_ros::Buffer::canTransform with a timeout, which polls every 1 % of the timeout). It returns
  /// at the first poll that finds the transform. It does not wait when built on a plain BufferCore,
  /// on a tf2_ros::Buffer that no listener thread fills (nothing could arrive while the caller
  /// blocks), or for ros::Time(0). In a callback, prefer tf2_ros::MessageFilter, which does not block.
  Pose2DLookup WaitForPose2D(const std::string& target_frame, const std::string& source_frame,
                             const ros::Time& stamp, const ros::Duration& timeout,
                             const ros::Duration& max_age = ros::Duration(0)) const;

  TfLookupCounts counts() const;
  void ResetCounts();

 private:
  Pose2DLookup Record(Pose2DLookup lookup, bool held) const;

  const tf2::BufferCore& buffer_;
  const tf2_ros::Buffer* ros_buffer_ = nullptr;  // set when the buffer can be waited on

  mutable std::atomic<std::uint64_t> interpolated_{0};
  mutable std::atomic<std::uint64_t> held_{0};
  mutable std::array<std::atomic<std::uint64_t>, kTfFailureKinds> failures_{};
};

}  // namespace sar_slam::ros_bridge
