// Wheel odometry of a differential-drive robot, and a sampled odometry motion-noise model.
#pragma once

#include "sar_slam/core/common/params.h"
#include "sar_slam/core/geometry/pose2d.h"

#include <Eigen/Core>

#include <random>
#include <string>

namespace sar_slam::core {

/// Geometry of a differential drive: wheel radii (m) and the distance between the wheels (m).
struct DiffDriveParams {
  double wheel_radius_left = 0.0;
  double wheel_radius_right = 0.0;
  double axle_length = 0.0;

  /// "" when usable, else a sentence naming the field (radii and axle must be positive and finite).
  std::string Validate() const;
};

/// The travelled distance and heading change for wheel rotations dtheta_left/right (radians):
///   d = (dθ_R r_R + dθ_L r_L) / 2,   Δθ = (dθ_R r_R − dθ_L r_L) / l.
struct DiffDriveStep {
  double distance = 0.0;
  double dtheta = 0.0;
};
DiffDriveStep DiffDriveIncrement(double dtheta_left, double dtheta_right, const DiffDriveParams& params);

/// Integrates one step exactly along the circular arc it describes (constant wheel speeds over the
/// step), from `start`. A step with |Δθ| < 1e-9 is integrated as a straight line.
Pose2D IntegrateArc(const Pose2D& start, const DiffDriveStep& step);

/// DiffDriveIncrement followed by IntegrateArc.
Pose2D IntegrateDiffDrive(const Pose2D& start, double dtheta_left, double dtheta_right,
                          const DiffDriveParams& params);

/// Noise of the odometry motion model (Thrun, Burgard & Fox, Probabilistic Robotics, 5.4): the
/// odometry step between two poses is split into a rotation, a translation and a second rotation,
/// each perturbed by zero-mean Gaussian noise whose standard deviation grows with the motion.
struct MotionNoise {
  double rot_per_rot = 0.05;      ///< α1: rad of rotation noise per rad of rotation
  double rot_per_trans = 0.01;    ///< α2: rad of rotation noise per metre of translation
  double trans_per_trans = 0.05;  ///< α3: m of translation noise per metre of translation
  double trans_per_rot = 0.01;    ///< α4: m of translation noise per rad of rotation

  /// "" when usable, else a sentence naming the field (each must be finite and >= 0).
  std::string Validate() const;
  /// The four parameters as options (names as above), for components that load them.
  static const OptionSchema<MotionNoise>& Schema();
};

/// Samples poses after an odometry step. The caller owns the random engine, so a seeded engine gives
/// a reproducible sequence.
class OdometryMotionModel {
 public:
  /// @param noise  validated noise parameters; Validate() must return "" (throws std::invalid_argument
  ///               with that message otherwise).
  explicit OdometryMotionModel(const MotionNoise& noise);

  /// A sample of the pose reached from `pose` when odometry measured `odom_from` -> `odom_to`.
  Pose2D Sample(const Pose2D& pose, const Pose2D& odom_from, const Pose2D& odom_to, std::mt19937_64& rng) const;

  /// The first-order covariance (x, y, θ, in the frame of `odom_from`) of the step odom_from -> odom_to.
  Eigen::Matrix3d StepCovariance(const Pose2D& odom_from, const Pose2D& odom_to) const;

  const MotionNoise& noise() const { return noise_; }

 private:
  struct Decomposed {
    double rot1, trans, rot2;
  };
  static Decomposed Decompose(const Pose2D& from, const Pose2D& to);

  MotionNoise noise_;
};

}  // namespace sar_slam::core
