// SE(2) poses: composition, inverse, relative pose, interpolation, and first-order covariance
// propagation through composition. Units REP-103 (metres, radians); angles are kept in (-pi, pi].
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <iosfwd>

namespace sar_slam::core {

/// Wraps an angle into (-pi, pi].
double NormalizeAngle(double angle);

/// Signed smallest difference a - b, in (-pi, pi].
double AngleDiff(double a, double b);

/// A rigid transform in the plane: rotation by theta, then translation by (x, y).
struct Pose2D {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;

  Pose2D() = default;
  Pose2D(double x_in, double y_in, double theta_in) : x(x_in), y(y_in), theta(theta_in) {}

  static Pose2D Identity() { return {}; }

  Eigen::Vector2d translation() const { return {x, y}; }
  Eigen::Matrix2d rotation() const;
  Eigen::Vector3d vector() const { return {x, y, theta}; }

  /// This pose followed by `other` expressed in this pose's frame (a ⊕ b).
  Pose2D operator*(const Pose2D& other) const;
  /// Maps a point from this pose's frame into the parent frame.
  Eigen::Vector2d operator*(const Eigen::Vector2d& point) const;

  Pose2D inverse() const;
};

/// a ⊕ b.
inline Pose2D Compose(const Pose2D& a, const Pose2D& b) { return a * b; }

/// The pose of `b` in the frame of `a`: a⁻¹ ⊕ b.
Pose2D Between(const Pose2D& a, const Pose2D& b);

/// Interpolation along the straight line in (x, y) and the shortest arc in theta.
/// t = 0 gives a, t = 1 gives b; t outside [0, 1] extrapolates.
Pose2D Interpolate(const Pose2D& a, const Pose2D& b, double t);

/// Jacobians of c = a ⊕ b with respect to a and to b (3x3 each, order x, y, theta).
void ComposeJacobians(const Pose2D& a, const Pose2D& b, Eigen::Matrix3d* j_a, Eigen::Matrix3d* j_b);

/// A pose with its 3x3 covariance (x, y, theta).
struct PoseWithCovariance {
  Pose2D pose;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
};

/// c = a ⊕ b with covariance J_a Σ_a J_aᵀ + J_b Σ_b J_bᵀ (a and b independent).
PoseWithCovariance ComposeWithCovariance(const PoseWithCovariance& a, const PoseWithCovariance& b);

/// Yaw of a unit quaternion (rotation about z), for planar use of 3-D orientations.
double YawFromQuaternion(const Eigen::Quaterniond& q);

/// The planar pose as a 3-D rigid transform (z = 0, rotation about z).
Eigen::Isometry3d ToIsometry3d(const Pose2D& pose);

/// Projects a 3-D transform onto the plane: translation x, y and yaw; z, roll, pitch dropped.
Pose2D FromIsometry3d(const Eigen::Isometry3d& transform);

std::ostream& operator<<(std::ostream& out, const Pose2D& pose);

}  // namespace sar_slam::core
