#include "sar_slam/core/geometry/pose2d.h"

#include <cmath>
#include <ostream>

namespace sar_slam::core {

double NormalizeAngle(double angle) {
  double wrapped = std::remainder(angle, 2.0 * M_PI);  // in [-pi, pi]
  if (wrapped <= -M_PI) wrapped += 2.0 * M_PI;
  return wrapped;
}

double AngleDiff(double a, double b) { return NormalizeAngle(a - b); }

Eigen::Matrix2d Pose2D::rotation() const {
  const double c = std::cos(theta), s = std::sin(theta);
  Eigen::Matrix2d r;
  r << c, -s, s, c;
  return r;
}

Pose2D Pose2D::operator*(const Pose2D& other) const {
  const double c = std::cos(theta), s = std::sin(theta);
  return {x + c * other.x - s * other.y, y + s * other.x + c * other.y,
          NormalizeAngle(theta + other.theta)};
}

Eigen::Vector2d Pose2D::operator*(const Eigen::Vector2d& point) const {
  return rotation() * point + translation();
}

Pose2D Pose2D::inverse() const {
  const double c = std::cos(theta), s = std::sin(theta);
  return {-c * x - s * y, s * x - c * y, NormalizeAngle(-theta)};
}

Pose2D Between(const Pose2D& a, const Pose2D& b) { return a.inverse() * b; }

Pose2D Interpolate(const Pose2D& a, const Pose2D& b, double t) {
  return {a.x + t * (b.x - a.x), a.y + t * (b.y - a.y),
          NormalizeAngle(a.theta + t * AngleDiff(b.theta, a.theta))};
}

void ComposeJacobians(const Pose2D& a, const Pose2D& b, Eigen::Matrix3d* j_a, Eigen::Matrix3d* j_b) {
  const double c = std::cos(a.theta), s = std::sin(a.theta);
  if (j_a != nullptr) {
    *j_a << 1.0, 0.0, -s * b.x - c * b.y,  //
        0.0, 1.0, c * b.x - s * b.y,       //
        0.0, 0.0, 1.0;
  }
  if (j_b != nullptr) {
    *j_b << c, -s, 0.0,  //
        s, c, 0.0,       //
        0.0, 0.0, 1.0;
  }
}

PoseWithCovariance ComposeWithCovariance(const PoseWithCovariance& a, const PoseWithCovariance& b) {
  Eigen::Matrix3d j_a, j_b;
  ComposeJacobians(a.pose, b.pose, &j_a, &j_b);
  PoseWithCovariance c;
  c.pose = a.pose * b.pose;
  c.covariance = j_a * a.covariance * j_a.transpose() + j_b * b.covariance * j_b.transpose();
  return c;
}

double YawFromQuaternion(const Eigen::Quaterniond& q) {
  return std::atan2(2.0 * (q.w() * q.z() + q.x() * q.y()), 1.0 - 2.0 * (q.y() * q.y() + q.z() * q.z()));
}

Eigen::Isometry3d ToIsometry3d(const Pose2D& pose) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(pose.theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  t.translation() = Eigen::Vector3d(pose.x, pose.y, 0.0);
  return t;
}

Pose2D FromIsometry3d(const Eigen::Isometry3d& transform) {
  const Eigen::Quaterniond q(transform.rotation());
  return {transform.translation().x(), transform.translation().y(), YawFromQuaternion(q)};
}

std::ostream& operator<<(std::ostream& out, const Pose2D& pose) {
  return out << "(x=" << pose.x << ", y=" << pose.y << ", theta=" << pose.theta << ")";
}

}  // namespace sar_slam::core
