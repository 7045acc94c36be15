// A planar laser scan in the sensor frame, independent of ROS, and the REP-117 reading of its
// ranges: every value is classified explicitly before it is used.
#pragma once

#include "sar_slam/core/geometry/pose2d.h"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace sar_slam::core {

/// Mirrors sensor_msgs/LaserScan: beam i points at angle_min + i * angle_increment.
struct LaserScan {
  double stamp = 0.0;  ///< acquisition time of the first beam, seconds
  std::string frame_id;
  float angle_min = 0.0f;
  float angle_increment = 0.0f;
  float time_increment = 0.0f;
  float scan_time = 0.0f;
  float range_min = 0.0f;
  float range_max = 0.0f;
  std::vector<float> ranges;
  std::vector<float> intensities;

  double BeamAngle(std::size_t i) const { return angle_min + static_cast<double>(i) * angle_increment; }
  double AngleMax() const { return ranges.empty() ? angle_min : BeamAngle(ranges.size() - 1); }
};

/// What one range value means (REP-117).
enum class BeamKind {
  kHit,        ///< finite, in [range_min, range_max]: an obstacle at that range
  kNoReturn,   ///< +inf, or finite above range_max: nothing within range_max; free space ahead
  kTooClose,   ///< -inf, or finite below range_min: an object too close to measure
  kInvalid,    ///< NaN: an erroneous reading, carries no information
};

BeamKind ClassifyRange(float range, float range_min, float range_max);

/// Counts of each kind of beam in one scan.
struct BeamCounts {
  std::size_t hits = 0;
  std::size_t no_return = 0;
  std::size_t too_close = 0;
  std::size_t invalid = 0;

  /// Beams that say something about the world: a hit, or free space up to range_max.
  std::size_t usable() const { return hits + no_return; }
  BeamCounts& operator+=(const BeamCounts& other);
};

/// The scan of a laser mounted upside down, as seen from above: beam i points at -BeamAngle(i)
/// (angle_min and angle_increment negated), which with the mount's heading (that of the laser's
/// x axis) puts every beam where it went.
void MirrorBeamAngles(LaserScan* scan);

/// The kinds of `scan`'s beams (ClassifyRange), counted.
BeamCounts CountBeams(const LaserScan& scan);

/// One beam, resolved: its direction and what it tells in the frame of the points.
struct Beam {
  BeamKind kind = BeamKind::kInvalid;
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();  ///< sensor position
  Eigen::Vector2d end = Eigen::Vector2d::Zero();     ///< hit point (kHit); point at range_max (kNoReturn)
  double range = 0.0;                                 ///< measured range (kHit) or range_max (kNoReturn)
};

/// Resolves every beam of `scan` seen from `sensor_pose` (the sensor's pose in the output frame,
/// for example map ⊕ base ⊕ mount). kTooClose and kInvalid beams are returned with their kind so
/// callers count them; they carry no geometry.
std::vector<Beam> ScanToBeams(const LaserScan& scan, const Pose2D& sensor_pose, BeamCounts* counts = nullptr);

/// The hit points only (kHit beams), in the frame of `sensor_pose`.
std::vector<Eigen::Vector2d> ScanToPoints(const LaserScan& scan, const Pose2D& sensor_pose);

/// Checks that a scan's header fields are usable: positive increment and range_max, range_min >= 0,
/// range_min < range_max, intensities empty or the same length as ranges. Returns "" when valid, else a
/// sentence naming the field.
std::string ValidateScan(const LaserScan& scan);

}  // namespace sar_slam::core
