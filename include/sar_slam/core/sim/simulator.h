// The simulator's clock and state, without ROS: a scene's world, the robot driven by velocity
// commands, and the sensors sampled at their own rates in simulated time. The sim node and the
// record_scenario tool both run it; the same scene, options, seed and command stream give the same
// outputs, bit for bit (one seeded engine per noise source, stamps from step counts).
#pragma once

#include "sar_slam/core/common/params.h"
#include "sar_slam/core/sim/robot.h"
#include "sar_slam/core/sim/scene.h"
#include "sar_slam/core/sim/stereo_render.h"

#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

namespace sar_slam::core {

struct SimulatorOptions {
  std::string robot = "pioneer3dx";       ///< RobotProfile::ByName
  std::string laser = "hokuyo_urg04lx";   ///< hokuyo_urg04lx, sick_lms200_181, sick_lms200_361
  int seed = 1;                           ///< sensor noise and odometry drift
  double physics_rate = 50.0;             ///< Hz, robot integration steps
  double laser_rate = 10.0;               ///< Hz (URG-04LX: 10)
  double odom_rate = 25.0;                ///< Hz (a divisor of physics_rate: evenly spaced)
  double stereo_rate = 2.0;               ///< Hz, 0 disables the camera
  double start_stamp = 1700000000.0;      ///< s, the first tick's time (ROS time 0 means unset)
  // Odometry drift (drive.h): systematic scale and heading errors, random walk per metre / radian.
  double odom_scale_error = 0.01;
  double odom_heading_bias_per_metre = 0.0044;
  double odom_noise_per_metre = 0.01;
  double odom_heading_noise_per_metre = 0.005;
  double odom_noise_per_radian = 0.01;
  StereoCameraOptions camera;  ///< mount_height is taken from the robot profile

  static const OptionSchema<SimulatorOptions>& Schema();
  Status Validate() const { return Schema().Validate(*this); }
  OdometryDrift Drift() const;
};

/// The laser profile named `name` (see SimulatorOptions::laser).
Result<LaserProfile> LaserProfileByName(const std::string& name);

/// Drives toward waypoints in turn: turn towards the next one, slowing in sharp turns, until within
/// `tolerance`. Gives the (linear, angular) command a teleoperator or a planner would send.
class WaypointFollower {
 public:
  WaypointFollower(std::vector<Eigen::Vector2d> waypoints, double max_speed, double max_turn_rate,
                   double tolerance = 0.3);
  /// The command at `pose`; (0, 0) once every waypoint is reached.
  std::pair<double, double> Command(const Pose2D& pose);
  bool done() const { return next_ >= waypoints_.size(); }
  std::size_t next() const { return next_; }

 private:
  std::vector<Eigen::Vector2d> waypoints_;
  double max_speed_, max_turn_rate_, tolerance_;
  std::size_t next_ = 0;
};

/// What became due in one tick.
struct SimTick {
  double stamp = 0.0;
  bool collided = false;
  bool odom_due = false;
  bool laser_due = false;
  bool stereo_due = false;
};

class Simulator {
 public:
  /// @throws std::invalid_argument with the problems when `options` do not validate.
  Simulator(const SceneSpec& scene, const SimulatorOptions& options);

  /// The velocity command (geometry_msgs/Twist linear.x, angular.z); held until the next one.
  void SetCommand(double linear, double angular) { robot_.SetCommand(linear, angular); }
  /// Advances one physics step (1 / physics_rate) and says which sensors are due at the new time.
  SimTick Step();

  double stamp() const;
  /// The scan at the current true pose, in the laser frame.
  LaserScan Scan();
  /// The stereo pair at the current true pose.
  StereoPair Stereo();

  const SceneSpec& scene() const { return scene_; }
  const SimWorld& world() const { return world_; }
  const SimRobot& robot() const { return robot_; }
  const LaserProfile& laser() const { return laser_; }
  const SimulatorOptions& options() const { return options_; }
  /// The left camera's optical centre and heading in the world.
  Pose2D LeftCameraPose() const;
  /// base_link -> left camera optical centre (planar; height RobotProfile::stereo_height).
  Pose2D LeftCameraMount() const;

 private:
  static SimulatorOptions Checked(const SimulatorOptions& options);
  bool Due(double rate) const;

  SimulatorOptions options_;
  SceneSpec scene_;
  SimWorld world_;
  LaserProfile laser_;
  SimRobot robot_;
  std::mt19937_64 laser_rng_, camera_rng_;
  std::uint64_t ticks_ = 0;
};

}  // namespace sar_slam::core
