#include "sar_slam/core/sim/simulator.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sar_slam::core {

const OptionSchema<SimulatorOptions>& SimulatorOptions::Schema() {
  using O = SimulatorOptions;
  static const OptionSchema<O> schema =
      OptionSchema<O>()
          .String("robot", &O::robot, {"pioneer3dx", "crawler"}, "robot profile")
          .String("laser", &O::laser, {"hokuyo_urg04lx", "sick_lms200_181", "sick_lms200_361"}, "laser profile")
          .Int("seed", &O::seed, Range::AtLeast(0), "seed of sensor noise and odometry drift")
          .Double("physics_rate", &O::physics_rate, Range::Closed(1.0, 1000.0), "robot integration rate, Hz")
          .Double("laser_rate", &O::laser_rate, Range::OpenClosed(0.0, 100.0), "scan rate, Hz")
          .Double("odom_rate", &O::odom_rate, Range::OpenClosed(0.0, 1000.0), "odometry and tf rate, Hz")
          .Double("stereo_rate", &O::stereo_rate, Range::Closed(0.0, 60.0), "stereo pair rate, Hz; 0 disables")
          .Double("start_stamp", &O::start_stamp, Range::GreaterThan(0.0), "time of the first tick, s")
          .Double("odom_scale_error", &O::odom_scale_error, Range::Closed(-0.5, 0.5), "fraction of distance")
          .Double("odom_heading_bias_per_metre", &O::odom_heading_bias_per_metre, Range::Closed(-1.0, 1.0),
                  "rad per metre driven")
          .Double("odom_noise_per_metre", &O::odom_noise_per_metre, Range::Closed(0.0, 1.0), "m per sqrt(m)")
          .Double("odom_heading_noise_per_metre", &O::odom_heading_noise_per_metre, Range::Closed(0.0, 1.0),
                  "rad per sqrt(m)")
          .Double("odom_noise_per_radian", &O::odom_noise_per_radian, Range::Closed(0.0, 1.0), "rad per sqrt(rad)")
          .Nested("camera", &O::camera)
          .Rule("sensor rates at most the physics rate", {"physics_rate", "laser_rate", "odom_rate", "stereo_rate"},
                [](const O& o) {
                  return o.laser_rate <= o.physics_rate && o.odom_rate <= o.physics_rate && o.stereo_rate <= o.physics_rate;
                });
  return schema;
}

OdometryDrift SimulatorOptions::Drift() const {
  OdometryDrift d;
  d.scale_error = odom_scale_error;
  d.heading_bias_per_metre = odom_heading_bias_per_metre;
  d.noise_per_metre = odom_noise_per_metre;
  d.heading_noise_per_metre = odom_heading_noise_per_metre;
  d.noise_per_radian = odom_noise_per_radian;
  return d;
}

Result<LaserProfile> LaserProfileByName(const std::string& name) {
  if (name == "hokuyo_urg04lx") return LaserProfile::HokuyoUrg04lx();
  if (name == "sick_lms200_181") return LaserProfile::SickLms200(181);
  if (name == "sick_lms200_361") return LaserProfile::SickLms200(361);
  return Status::Error("unknown laser '" + name + "' (known: hokuyo_urg04lx, sick_lms200_181, sick_lms200_361)");
}

WaypointFollower::WaypointFollower(std::vector<Eigen::Vector2d> waypoints, double max_speed, double max_turn_rate,
                                   double tolerance)
    : waypoints_(std::move(waypoints)), max_speed_(max_speed), max_turn_rate_(max_turn_rate), tolerance_(tolerance) {}

std::pair<double, double> WaypointFollower::Command(const Pose2D& pose) {
  while (next_ < waypoints_.size() && (waypoints_[next_] - pose.translation()).norm() < tolerance_) ++next_;
  if (done()) return {0.0, 0.0};
  const Eigen::Vector2d to_goal = waypoints_[next_] - pose.translation();
  const double heading_error = AngleDiff(std::atan2(to_goal.y(), to_goal.x()), pose.theta);
  const double turn = std::clamp(2.0 * heading_error, -max_turn_rate_, max_turn_rate_);
  // Slow down in sharp turns, so the robot turns almost on the spot at a corner.
  const double speed = max_speed_ * std::pow(std::max(0.0, std::cos(heading_error)), 4.0) *
                       std::min(1.0, to_goal.norm() / 0.5 + 0.3);
  return {speed, turn};
}

SimulatorOptions Simulator::Checked(const SimulatorOptions& options) {
  const Status status = options.Validate();
  if (!status.ok()) throw std::invalid_argument(status.message());
  return options;
}

Simulator::Simulator(const SceneSpec& scene, const SimulatorOptions& options)
    : options_(Checked(options)),
      scene_(scene),
      world_(BuildWorld(scene)),
      laser_(LaserProfileByName(options_.laser).value()),
      robot_(RobotProfile::ByName(options_.robot).value(), scene.start, options_.Drift(),
             static_cast<std::uint64_t>(options_.seed) * 3 + 1),
      laser_rng_(static_cast<std::uint64_t>(options_.seed) * 3 + 2),
      camera_rng_(static_cast<std::uint64_t>(options_.seed) * 3 + 3) {
  // The camera's height is the robot's (its URDF), not an option of its own.
  options_.camera.mount_height = robot_.profile().stereo_height;
}

double Simulator::stamp() const { return options_.start_stamp + static_cast<double>(ticks_) / options_.physics_rate; }

bool Simulator::Due(double rate) const {
  if (rate <= 0.0) return false;
  // Due on the tick where the count of sensor periods elapsed goes up: exact rates in the long run
  // even when the physics rate is not a multiple of the sensor rate.
  const auto periods = [&](std::uint64_t ticks) {
    return static_cast<std::uint64_t>(std::floor(static_cast<double>(ticks) * rate / options_.physics_rate + 1e-9));
  };
  return ticks_ == 0 || periods(ticks_) != periods(ticks_ - 1);
}

SimTick Simulator::Step() {
  SimTick tick;
  tick.collided = robot_.Step(world_, 1.0 / options_.physics_rate).collided;
  ++ticks_;
  tick.stamp = stamp();
  tick.odom_due = Due(options_.odom_rate);
  tick.laser_due = Due(options_.laser_rate);
  tick.stereo_due = Due(options_.stereo_rate);
  return tick;
}

LaserScan Simulator::Scan() {
  const Pose2D sensor = robot_.truth() * robot_.profile().laser_mount;
  return SimulateScan(world_, sensor, laser_, robot_.profile().laser_height, stamp(), &laser_rng_);
}

Pose2D Simulator::LeftCameraMount() const {
  return robot_.profile().stereo_mount * Pose2D(0.0, options_.camera.baseline / 2.0, 0.0);
}

Pose2D Simulator::LeftCameraPose() const { return robot_.truth() * LeftCameraMount(); }

StereoPair Simulator::Stereo() { return RenderStereo(world_, LeftCameraPose(), options_.camera, &camera_rng_); }

}  // namespace sar_slam::core
