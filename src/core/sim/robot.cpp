#include "sar_slam/core/sim/robot.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sar_slam::core {

RobotProfile RobotProfile::Pioneer3dx() {
  RobotProfile p;
  p.name = "pioneer3dx";
  p.max_speed = 0.75;
  p.max_turn_rate = 100.0 * M_PI / 180.0;
  p.max_accel = 0.3;
  p.max_turn_accel = 100.0 * M_PI / 180.0;
  p.footprint_radius = 0.3;
  p.step_height = 0.02;
  // Mounts as in urdf/pioneer3dx.urdf: base_link 0.0975 m above the floor, laser 0.2895 m and
  // the stereo head 0.3732 m above base_link, both 0.1095 m ahead.
  p.base_height = 0.0975;
  p.laser_mount = Pose2D(0.1095, 0.0, 0.0);
  p.laser_height = 0.0975 + 0.2895;
  p.stereo_mount = Pose2D(0.1095, 0.0, 0.0);
  p.stereo_height = 0.0975 + 0.3732;
  return p;
}

RobotProfile RobotProfile::Crawler() {
  RobotProfile p;
  p.name = "crawler";
  p.max_speed = 0.4;
  p.max_turn_rate = 1.0;
  p.max_accel = 0.5;
  p.max_turn_accel = 1.5;
  p.footprint_radius = 0.35;
  p.step_height = 0.2;
  // Mounts as in urdf/crawler.urdf: base_link 0.085 m above the floor.
  p.base_height = 0.085;
  p.laser_mount = Pose2D(0.2, 0.0, 0.0);
  p.laser_height = 0.085 + 0.265;
  p.stereo_mount = Pose2D(0.242, 0.0, 0.0);
  p.stereo_height = 0.085 + 0.1287;
  return p;
}

Result<RobotProfile> RobotProfile::ByName(const std::string& name) {
  if (name == "pioneer3dx") return Pioneer3dx();
  if (name == "crawler") return Crawler();
  return Status::Error("unknown robot '" + name + "' (known: pioneer3dx, crawler)");
}

Status RobotProfile::Validate() const {
  Status status;
  const std::pair<const char*, double> positive[] = {
      {"max_speed", max_speed},   {"max_turn_rate", max_turn_rate}, {"max_accel", max_accel},
      {"max_turn_accel", max_turn_accel}, {"footprint_radius", footprint_radius}, {"laser_height", laser_height},
      {"stereo_height", stereo_height}};
  for (const auto& [field, value] : positive) {
    if (!(value > 0.0) || !std::isfinite(value)) status.Add("robot " + name + ": " + field + " must be positive and finite");
  }
  if (!(step_height >= 0.0) || !std::isfinite(step_height)) status.Add("robot " + name + ": step_height must be >= 0");
  if (!(base_height >= 0.0) || !std::isfinite(base_height)) status.Add("robot " + name + ": base_height must be >= 0");
  return status;
}

SimRobot::SimRobot(const RobotProfile& profile, const Pose2D& start, const OdometryDrift& drift, std::uint64_t seed)
    : profile_(profile), drift_(drift), rng_(seed), truth_(start), odom_(start) {
  const Status status = profile.Validate();
  if (!status.ok()) throw std::invalid_argument(status.message());
}

void SimRobot::SetCommand(double linear, double angular) {
  // A NaN command is treated as stop: nothing in a Twist may make the robot move unpredictably.
  cmd_v_ = std::isfinite(linear) ? std::clamp(linear, -profile_.max_speed, profile_.max_speed) : 0.0;
  cmd_w_ = std::isfinite(angular) ? std::clamp(angular, -profile_.max_turn_rate, profile_.max_turn_rate) : 0.0;
}

StepOutcome SimRobot::Step(const SimWorld& world, double dt) {
  StepOutcome outcome;
  if (!(dt > 0.0)) return outcome;
  v_ += std::clamp(cmd_v_ - v_, -profile_.max_accel * dt, profile_.max_accel * dt);
  w_ += std::clamp(cmd_w_ - w_, -profile_.max_turn_accel * dt, profile_.max_turn_accel * dt);
  const DiffDriveStep step{v_ * dt, w_ * dt};
  const Pose2D next = IntegrateArc(truth_, step);
  // A move that does not reduce the clearance is always allowed, so a robot touching a wall can
  // turn on the spot and back away.
  const double clearance_now = world.Clearance(truth_.translation(), profile_.step_height);
  const double clearance_next = world.Clearance(next.translation(), profile_.step_height);
  if (clearance_next < profile_.footprint_radius && clearance_next < clearance_now) {
    // The bumpers stop the wheels' common motion; turning on the spot moves no part of a circular
    // footprint closer to anything, so the rotation goes on (a robot against a wall can turn away).
    outcome.collided = true;
    v_ = 0.0;
    ++collisions_;
    const DiffDriveStep turn{0.0, w_ * dt};
    truth_ = IntegrateArc(truth_, turn);
    odom_ = DriftOdometry(odom_, turn, drift_, rng_);
    outcome.step = turn;
    return outcome;
  }
  truth_ = next;
  odom_ = DriftOdometry(odom_, step, drift_, rng_);
  outcome.step = step;
  return outcome;
}

}  // namespace sar_slam::core
