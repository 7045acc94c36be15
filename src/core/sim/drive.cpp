#include "sar_slam/core/sim/drive.h"

#include <algorithm>
#include <cmath>

namespace sar_slam::core {

Pose2D DriftOdometry(const Pose2D& odom, const DiffDriveStep& true_step, const OdometryDrift& drift,
                     std::mt19937_64& rng) {
  std::normal_distribution<double> unit(0.0, 1.0);
  const double d = std::abs(true_step.distance);
  const double dtheta = std::abs(true_step.dtheta);
  DiffDriveStep measured;
  measured.distance = true_step.distance * (1.0 + drift.scale_error) + unit(rng) * drift.noise_per_metre * std::sqrt(d);
  measured.dtheta = true_step.dtheta + drift.heading_bias_per_metre * d +
                    unit(rng) * std::sqrt(drift.noise_per_radian * drift.noise_per_radian * dtheta +
                                          drift.heading_noise_per_metre * drift.heading_noise_per_metre * d);
  return IntegrateArc(odom, measured);
}

std::vector<DriveFrame> DriveWaypoints(const SegmentWorld& world, const Pose2D& start,
                                       const std::vector<Eigen::Vector2d>& waypoints, double start_stamp,
                                       const DriveOptions& options) {
  std::mt19937_64 rng(options.seed);
  const double dt = 1.0 / options.rate_hz;
  std::vector<DriveFrame> frames;
  Pose2D truth = start, odom = start;
  std::size_t target = 0;
  // Bounded: at most ten times the time needed to drive the route at full speed, plus a minute.
  double route_length = 0.0;
  Eigen::Vector2d previous = start.translation();
  for (const Eigen::Vector2d& w : waypoints) {
    route_length += (w - previous).norm();
    previous = w;
  }
  const std::size_t max_frames = static_cast<std::size_t>((10.0 * route_length / options.max_speed + 60.0) * options.rate_hz);
  while (target < waypoints.size() && frames.size() < max_frames) {
    // Stamps from the frame count, not by summing dt, so they do not accumulate rounding error.
    const double stamp = start_stamp + static_cast<double>(frames.size()) * dt;
    const Pose2D sensor = truth * options.laser_mount;
    frames.push_back({stamp, truth, odom, SimulateScan(world, sensor, options.laser, stamp, &rng)});

    const Eigen::Vector2d to_goal = waypoints[target] - truth.translation();
    if (to_goal.norm() < options.waypoint_tolerance) {
      ++target;
      continue;
    }
    const double heading_error = AngleDiff(std::atan2(to_goal.y(), to_goal.x()), truth.theta);
    const double turn = std::clamp(2.0 * heading_error, -options.max_turn_rate, options.max_turn_rate);
    // Slow down in sharp turns so the robot turns almost on the spot at corners.
    const double speed = options.max_speed * std::max(0.0, std::cos(heading_error)) *
                         std::min(1.0, to_goal.norm() / 0.5 + 0.3);
    const DiffDriveStep step{speed * dt, turn * dt};
    truth = IntegrateArc(truth, step);
    odom = DriftOdometry(odom, step, options.drift, rng);
  }
  return frames;
}

DemoScenario OfficeLoopDemo() {
  DemoScenario demo;
  SegmentWorld& w = demo.world;
  // Outer walls: 20 x 14 m.
  w.AddBox({0.0, 0.0}, {20.0, 14.0});
  // The central block of rooms (4..16 x 4..10), leaving a 4 m wide corridor loop around it, with
  // walls between rooms and two doors (gaps) onto the corridor.
  w.AddWall({4.0, 4.0}, {16.0, 4.0});
  w.AddWall({16.0, 4.0}, {16.0, 10.0});
  w.AddWall({16.0, 10.0}, {11.0, 10.0});
  w.AddWall({10.0, 10.0}, {4.0, 10.0});  // door 10..11 on the north side
  w.AddWall({4.0, 10.0}, {4.0, 7.5});
  w.AddWall({4.0, 6.5}, {4.0, 4.0});     // door on the west side
  w.AddWall({10.0, 4.0}, {10.0, 10.0});  // wall between the two rooms
  // Furniture and clutter in the corridor and the rooms, so the scans have structure to match.
  w.AddBox({1.0, 1.0}, {1.8, 1.6});
  w.AddBox({8.0, 0.4}, {8.6, 1.0});
  w.AddBox({18.8, 6.0}, {19.6, 6.8});
  w.AddBox({13.0, 13.0}, {14.5, 13.7});
  w.AddBox({6.0, 6.0}, {7.0, 7.2});
  w.AddBox({12.5, 5.5}, {13.5, 8.0});
  w.AddPolygon({{0.4, 8.0}, {1.1, 8.9}, {0.3, 9.4}});  // a fallen cabinet at an angle
  w.AddWall({19.99, 2.0}, {18.8, 3.2});                   // a leaning board in the east corner
  demo.start = Pose2D(2.0, 2.5, 0.0);
  const std::vector<Eigen::Vector2d> loop = {{17.5, 2.2}, {18.0, 12.0}, {2.2, 12.0}, {2.0, 2.5}};
  // One lap, then the first corridor again: the robot comes back to where it started (a loop to close).
  demo.waypoints = loop;
  demo.waypoints.push_back({17.5, 2.2});
  return demo;
}

}  // namespace sar_slam::core
