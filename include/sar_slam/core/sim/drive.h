// Driving a differential-drive robot along waypoints in a segment world, with drifting wheel
// odometry and a simulated laser: the generator of the project's own demo and test bags.
#pragma once

#include "sar_slam/core/odometry/diff_drive.h"
#include "sar_slam/core/sim/segment_world.h"

#include <cstdint>
#include <vector>

namespace sar_slam::core {

/// Systematic and random error of wheel odometry, per step of true motion (d metres, dθ radians):
///   d_odom  = d (1 + scale_error) + N(0, noise_per_metre² |d|)
///   dθ_odom = dθ + heading_bias_per_metre d + N(0, noise_per_radian² |dθ| + heading_noise_per_metre² |d|)
struct OdometryDrift {
  double scale_error = 0.01;             ///< fraction of the distance
  double heading_bias_per_metre = 0.0044;  ///< rad per metre driven (0.25 deg/m)
  double noise_per_metre = 0.01;         ///< m / sqrt(m)
  double heading_noise_per_metre = 0.005;  ///< rad / sqrt(m)
  double noise_per_radian = 0.01;        ///< rad / sqrt(rad)
};

/// Applies one step of drift to the odometry pose.
Pose2D DriftOdometry(const Pose2D& odom, const DiffDriveStep& true_step, const OdometryDrift& drift,
                     std::mt19937_64& rng);

struct DriveOptions {
  double rate_hz = 10.0;          ///< control, odometry and laser rate
  double max_speed = 0.5;         ///< m/s
  double max_turn_rate = 0.8;     ///< rad/s
  double waypoint_tolerance = 0.25;  ///< m
  Pose2D laser_mount{0.15, 0.0, 0.0};  ///< base_link -> laser
  LaserProfile laser = LaserProfile::HokuyoUrg04lx();
  OdometryDrift drift;
  std::uint64_t seed = 1;
};

/// One control period: the truth, what the odometry says, and the scan taken there.
struct DriveFrame {
  double stamp = 0.0;
  Pose2D truth;
  Pose2D odom;
  LaserScan scan;
};

/// Drives from `start` through `waypoints` in order (turning towards the next waypoint, slowing in
/// sharp turns) and records a frame every period. Deterministic for a given seed.
std::vector<DriveFrame> DriveWaypoints(const SegmentWorld& world, const Pose2D& start,
                                       const std::vector<Eigen::Vector2d>& waypoints, double start_stamp,
                                       const DriveOptions& options);

/// The demo world: an office floor of about 20 x 14 m with a corridor loop around a block of rooms,
/// doors and furniture, plus a route that drives the loop once and then its first corridor again.
struct DemoScenario {
  SegmentWorld world;
  Pose2D start;
  std::vector<Eigen::Vector2d> waypoints;
};
DemoScenario OfficeLoopDemo();

}  // namespace sar_slam::core
