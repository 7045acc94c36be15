#include "sar_slam/core/sensors/laser_scan.h"

#include <cmath>
#include <sstream>

namespace sar_slam::core {

BeamKind ClassifyRange(float range, float range_min, float range_max) {
  if (std::isnan(range)) return BeamKind::kInvalid;
  if (std::isinf(range)) return range > 0.0f ? BeamKind::kNoReturn : BeamKind::kTooClose;
  if (range < range_min) return BeamKind::kTooClose;
  if (range > range_max) return BeamKind::kNoReturn;
  return BeamKind::kHit;
}

BeamCounts& BeamCounts::operator+=(const BeamCounts& other) {
  hits += other.hits;
  no_return += other.no_return;
  too_close += other.too_close;
  invalid += other.invalid;
  return *this;
}

void MirrorBeamAngles(LaserScan* scan) {
  scan->angle_min = -scan->angle_min;
  scan->angle_increment = -scan->angle_increment;
}

BeamCounts CountBeams(const LaserScan& scan) {
  BeamCounts counts;
  for (const float range : scan.ranges) {
    switch (ClassifyRange(range, scan.range_min, scan.range_max)) {
      case BeamKind::kHit: ++counts.hits; break;
      case BeamKind::kNoReturn: ++counts.no_return; break;
      case BeamKind::kTooClose: ++counts.too_close; break;
      case BeamKind::kInvalid: ++counts.invalid; break;
    }
  }
  return counts;
}

std::vector<Beam> ScanToBeams(const LaserScan& scan, const Pose2D& sensor_pose, BeamCounts* counts) {
  std::vector<Beam> beams(scan.ranges.size());
  BeamCounts local;
  const Eigen::Vector2d origin = sensor_pose.translation();
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    Beam& beam = beams[i];
    beam.origin = origin;
    beam.kind = ClassifyRange(scan.ranges[i], scan.range_min, scan.range_max);
    const double angle = sensor_pose.theta + scan.BeamAngle(i);
    const Eigen::Vector2d direction(std::cos(angle), std::sin(angle));
    switch (beam.kind) {
      case BeamKind::kHit:
        ++local.hits;
        beam.range = scan.ranges[i];
        beam.end = origin + beam.range * direction;
        break;
      case BeamKind::kNoReturn:
        ++local.no_return;
        beam.range = scan.range_max;
        beam.end = origin + beam.range * direction;
        break;
      case BeamKind::kTooClose:
        ++local.too_close;
        beam.end = origin;
        break;
      case BeamKind::kInvalid:
        ++local.invalid;
        beam.end = origin;
        break;
    }
  }
  if (counts != nullptr) *counts = local;
  return beams;
}

std::vector<Eigen::Vector2d> ScanToPoints(const LaserScan& scan, const Pose2D& sensor_pose) {
  std::vector<Eigen::Vector2d> points;
  points.reserve(scan.ranges.size());
  for (const Beam& beam : ScanToBeams(scan, sensor_pose)) {
    if (beam.kind == BeamKind::kHit) points.push_back(beam.end);
  }
  return points;
}

std::string ValidateScan(const LaserScan& scan) {
  std::ostringstream error;
  if (!std::isfinite(scan.angle_min) || !std::isfinite(scan.angle_increment) || scan.angle_increment == 0.0f) {
    error << "angle_increment must be finite and non-zero (got " << scan.angle_increment << ")";
  } else if (!(scan.range_max > 0.0f)) {
    error << "range_max must be positive (got " << scan.range_max << ")";
  } else if (!(scan.range_min >= 0.0f) || !(scan.range_min < scan.range_max)) {
    error << "range_min must be in [0, range_max) (got " << scan.range_min << ", range_max "
          << scan.range_max << ")";
  } else if (!scan.intensities.empty() && scan.intensities.size() != scan.ranges.size()) {
    error << "intensities has " << scan.intensities.size() << " values for " << scan.ranges.size()
          << " ranges";
  } else if (scan.ranges.empty()) {
    error << "scan has no beams";
  }
  return error.str();
}

}  // namespace sar_slam::core
