// A planar world of wall segments and a laser range finder cast against it. The first brick of the
// simulator: exact ranges (before noise) make analytic oracles possible in tests.
#pragma once

#include "sar_slam/core/geometry/pose2d.h"
#include "sar_slam/core/sensors/laser_scan.h"

#include <Eigen/Core>

#include <optional>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace sar_slam::core {

struct Segment {
  Eigen::Vector2d a;
  Eigen::Vector2d b;
};

class SegmentWorld {
 public:
  void AddWall(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { segments_.push_back({a, b}); }
  /// An axis-aligned box (four walls) with corners lo and hi.
  void AddBox(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi);
  /// A closed polygon of walls through `corners` (the last joins the first).
  void AddPolygon(const std::vector<Eigen::Vector2d>& corners);

  /// Distance from `origin` along the unit direction at `angle` to the nearest wall, if one is
  /// closer than `max_range`.
  std::optional<double> CastRay(const Eigen::Vector2d& origin, double angle, double max_range) const;
  /// As CastRay, also giving the index of the segment hit (into segments()).
  std::optional<std::pair<double, std::size_t>> CastRayToSegment(const Eigen::Vector2d& origin, double angle,
                                                                 double max_range) const;

  const std::vector<Segment>& segments() const { return segments_; }

 private:
  std::vector<Segment> segments_;
};

/// A laser range finder's geometry and error model.
struct LaserProfile {
  std::string name;
  double angle_min = 0.0;        ///< rad
  double angle_increment = 0.0;  ///< rad
  int beams = 0;
  double range_min = 0.0;  ///< m
  double range_max = 0.0;  ///< m
  double scan_time = 0.1;  ///< s per revolution
  double range_noise_fraction = 0.0;  ///< standard deviation as a fraction of the range
  /// A beam whose incidence on the surface (angle to its normal) exceeds this returns nothing; rad,
  /// pi/2 disables. The URG-04LX loses grazing echoes (Kneip et al., "Characterization of the compact
  /// Hokuyo URG-04LX 2D laser range scanner", ICRA 2009, report ranging errors growing past ~70 deg).
  double grazing_dropout_angle = M_PI / 2.0;

  /// Hokuyo URG-04LX: 240 deg over 683 steps of 0.3515625 deg (360/1024), 0.02-5.6 m, 10 Hz, ~1 %.
  static LaserProfile HokuyoUrg04lx();
  /// SICK LMS200: 180 deg, 181 or 361 beams, up to 80 m.
  static LaserProfile SickLms200(int beams);

  /// A scan with this profile's geometry and timing at `stamp` and `beams` ranges, all +inf (no
  /// return) until the caller casts them.
  LaserScan EmptyScan(double stamp) const;
};

/// The scan the profile measures at `sensor_pose`. A beam that hits nothing within range_max reads
/// +inf (REP-117), and so does one meeting its wall beyond profile.grazing_dropout_angle; noise is Gaussian in range, drawn from `rng` (null: no noise).
LaserScan SimulateScan(const SegmentWorld& world, const Pose2D& sensor_pose, const LaserProfile& profile,
                       double stamp, std::mt19937_64* rng);

}  // namespace sar_slam::core
