#include "sar_slam/core/sim/segment_world.h"

#include <cmath>
#include <limits>

namespace sar_slam::core {
namespace {

// Angle between a beam at `angle` and the normal of segment s, in [0, pi/2].
double IncidenceAngle(const Segment& s, double angle) {
  const Eigen::Vector2d e = (s.b - s.a).normalized();
  const double along = std::abs(std::cos(angle) * e.x() + std::sin(angle) * e.y());
  return std::asin(std::min(1.0, along));
}

}  // namespace

void SegmentWorld::AddBox(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) {
  AddPolygon({lo, {hi.x(), lo.y()}, hi, {lo.x(), hi.y()}});
}

void SegmentWorld::AddPolygon(const std::vector<Eigen::Vector2d>& corners) {
  for (std::size_t i = 0; i < corners.size(); ++i) AddWall(corners[i], corners[(i + 1) % corners.size()]);
}

std::optional<double> SegmentWorld::CastRay(const Eigen::Vector2d& origin, double angle, double max_range) const {
  const auto hit = CastRayToSegment(origin, angle, max_range);
  if (hit) return hit->first;
  return std::nullopt;
}

std::optional<std::pair<double, std::size_t>> SegmentWorld::CastRayToSegment(const Eigen::Vector2d& origin,
                                                                             double angle, double max_range) const {
  const Eigen::Vector2d d(std::cos(angle), std::sin(angle));
  double best = std::numeric_limits<double>::infinity();
  std::size_t best_index = 0;
  for (std::size_t i = 0; i < segments_.size(); ++i) {
    const Segment& s = segments_[i];
    // Solve origin + t d = a + u (b - a) for t >= 0, u in [0, 1] (2-D cross products).
    const Eigen::Vector2d e = s.b - s.a;
    const double denom = d.x() * e.y() - d.y() * e.x();
    if (std::abs(denom) < 1e-12) continue;  // parallel: a grazing ray sees no surface
    const Eigen::Vector2d w = s.a - origin;
    const double t = (w.x() * e.y() - w.y() * e.x()) / denom;
    const double u = (w.x() * d.y() - w.y() * d.x()) / denom;
    if (t >= 0.0 && u >= 0.0 && u <= 1.0 && t < best) {
      best = t;
      best_index = i;
    }
  }
  if (best < max_range) return std::make_pair(best, best_index);
  return std::nullopt;
}

LaserProfile LaserProfile::HokuyoUrg04lx() {
  LaserProfile p;
  p.name = "hokuyo_urg04lx";
  p.beams = 683;
  p.angle_increment = 2.0 * M_PI / 1024.0;
  p.angle_min = -p.angle_increment * (p.beams - 1) / 2.0;
  p.range_min = 0.02;
  p.range_max = 5.6;
  p.scan_time = 0.1;
  p.range_noise_fraction = 0.01;
  p.grazing_dropout_angle = 80.0 * M_PI / 180.0;
  return p;
}

LaserProfile LaserProfile::SickLms200(int beams) {
  LaserProfile p;
  p.name = "sick_lms200";
  p.beams = beams;
  p.angle_increment = M_PI / (beams - 1);
  p.angle_min = -M_PI / 2.0;
  p.range_min = 0.0;
  p.range_max = 80.0;
  p.scan_time = 1.0 / 75.0;
  p.range_noise_fraction = 0.0025;
  return p;
}

LaserScan LaserProfile::EmptyScan(double stamp) const {
  LaserScan scan;
  scan.stamp = stamp;
  scan.angle_min = static_cast<float>(angle_min);
  scan.angle_increment = static_cast<float>(angle_increment);
  scan.scan_time = static_cast<float>(scan_time);
  scan.time_increment = static_cast<float>(scan_time / 1024.0);
  scan.range_min = static_cast<float>(range_min);
  scan.range_max = static_cast<float>(range_max);
  scan.ranges.assign(static_cast<std::size_t>(beams), std::numeric_limits<float>::infinity());
  return scan;
}

LaserScan SimulateScan(const SegmentWorld& world, const Pose2D& sensor_pose, const LaserProfile& profile,
                       double stamp, std::mt19937_64* rng) {
  LaserScan scan = profile.EmptyScan(stamp);
  std::normal_distribution<double> unit(0.0, 1.0);
  for (int i = 0; i < profile.beams; ++i) {
    const double angle = sensor_pose.theta + profile.angle_min + i * profile.angle_increment;
    const auto hit = world.CastRayToSegment(sensor_pose.translation(), angle, profile.range_max);
    if (!hit || IncidenceAngle(world.segments()[hit->second], angle) > profile.grazing_dropout_angle) {
      scan.ranges[static_cast<std::size_t>(i)] = std::numeric_limits<float>::infinity();
      continue;
    }
    double r = hit->first;
    if (rng != nullptr && profile.range_noise_fraction > 0.0) r += unit(*rng) * profile.range_noise_fraction * r;
    scan.ranges[static_cast<std::size_t>(i)] = static_cast<float>(r);
  }
  return scan;
}

}  // namespace sar_slam::core
