// The simulated robot: a differential drive following velocity commands (/cmd_vel) within
// acceleration and speed limits, a circular footprint that stops it on contact, and wheel odometry
// that drifts (drive.h's OdometryDrift model).
#pragma once

#include "sar_slam/core/common/status.h"
#include "sar_slam/core/geometry/pose2d.h"
#include "sar_slam/core/sim/drive.h"
#include "sar_slam/core/sim/sim_world.h"

#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace sar_slam::core {

struct RobotProfile {
  std::string name;
  double max_speed = 0.0;         ///< m/s, forward and backward
  double max_turn_rate = 0.0;     ///< rad/s
  double max_accel = 0.0;         ///< m/s²
  double max_turn_accel = 0.0;    ///< rad/s²
  double footprint_radius = 0.0;  ///< m, circle about base_link
  double step_height = 0.0;       ///< m, obstacles no taller than this are driven over
  // Sensor mounts agree with urdf/NAME.urdf (a ros test checks them against it).
  double base_height = 0.0;       ///< base_link above the floor, m
  Pose2D laser_mount;             ///< base_link -> laser, planar
  double laser_height = 0.3;      ///< beam plane above the floor, m
  Pose2D stereo_mount;            ///< base_link -> stereo_link (midway between the cameras), planar
  double stereo_height = 0.5;     ///< optical centres above the floor, m

  /// Pioneer 3-DX (MobileRobots operations manual): 1.2 m/s and 300 deg/s peak, here limited to
  /// ARIA's default motion limits (0.75 m/s, 100 deg/s, 0.3 m/s², 100 deg/s²); 455 x 381 mm body,
  /// circumscribed radius 0.3 m; URG-04LX on the top plate, stereo head on a mast.
  static RobotProfile Pioneer3dx();
  /// A tracked crawler of the rescue-robot class (e.g. Kenaf, PackBot): slower and wider, climbs
  /// debris up to 0.2 m.
  static RobotProfile Crawler();
  /// "pioneer3dx" or "crawler". @return the profile, or an error naming the known ones.
  static Result<RobotProfile> ByName(const std::string& name);

  /// Problems naming each field that is not positive and finite.
  Status Validate() const;
};

/// What one Step did.
struct StepOutcome {
  bool collided = false;  ///< the move would have touched an obstacle: the robot only turned
  DiffDriveStep step;     ///< the true motion made
};

class SimRobot {
 public:
  /// @throws std::invalid_argument when the profile does not validate.
  SimRobot(const RobotProfile& profile, const Pose2D& start, const OdometryDrift& drift, std::uint64_t seed);

  /// The velocity wanted (a geometry_msgs/Twist's linear.x and angular.z), clamped to the limits.
  void SetCommand(double linear, double angular);

  /// Advances by dt seconds: the velocity moves towards the command by at most accel * dt, the
  /// pose follows the arc of that velocity exactly (IntegrateArc), unless the footprint would
  /// then touch a surface taller than step_height: then the robot does not translate, its linear
  /// velocity drops to zero and the collision is counted; it still turns on the spot at its angular
  /// velocity. The odometry integrates the true step with drift.
  StepOutcome Step(const SimWorld& world, double dt);

  const Pose2D& truth() const { return truth_; }
  const Pose2D& odom() const { return odom_; }
  double linear_velocity() const { return v_; }
  double angular_velocity() const { return w_; }
  std::size_t collisions() const { return collisions_; }
  const RobotProfile& profile() const { return profile_; }

 private:
  RobotProfile profile_;
  OdometryDrift drift_;
  std::mt19937_64 rng_;
  Pose2D truth_, odom_;
  double v_ = 0.0, w_ = 0.0, cmd_v_ = 0.0, cmd_w_ = 0.0;
  std::size_t collisions_ = 0;
};

}  // namespace sar_slam::core
