#include "sar_slam/core/odometry/diff_drive.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace sar_slam::core {

namespace {

bool PositiveFinite(double v) { return std::isfinite(v) && v > 0.0; }

// Below this translation (m) the direction of travel is undefined: the step is a pure rotation.
constexpr double kMinTranslationForHeading = 1e-6;

}  // namespace

std::string DiffDriveParams::Validate() const {
  std::ostringstream error;
  if (!PositiveFinite(wheel_radius_left)) {
    error << "wheel_radius_left must be positive (got " << wheel_radius_left << ")";
  } else if (!PositiveFinite(wheel_radius_right)) {
    error << "wheel_radius_right must be positive (got " << wheel_radius_right << ")";
  } else if (!PositiveFinite(axle_length)) {
    error << "axle_length must be positive (got " << axle_length << ")";
  }
  return error.str();
}

DiffDriveStep DiffDriveIncrement(double dtheta_left, double dtheta_right, const DiffDriveParams& params) {
  const double left = dtheta_left * params.wheel_radius_left;
  const double right = dtheta_right * params.wheel_radius_right;
  return {(right + left) / 2.0, (right - left) / params.axle_length};
}

Pose2D IntegrateArc(const Pose2D& start, const DiffDriveStep& step) {
  if (std::abs(step.dtheta) < 1e-9) {
    // Straight line; also the limit of the arc formula below as dtheta -> 0.
    const double heading = start.theta + step.dtheta / 2.0;
    return {start.x + step.distance * std::cos(heading), start.y + step.distance * std::sin(heading),
            NormalizeAngle(start.theta + step.dtheta)};
  }
  const double radius = step.distance / step.dtheta;
  const double end_theta = start.theta + step.dtheta;
  return {start.x + radius * (std::sin(end_theta) - std::sin(start.theta)),
          start.y - radius * (std::cos(end_theta) - std::cos(start.theta)), NormalizeAngle(end_theta)};
}

Pose2D IntegrateDiffDrive(const Pose2D& start, double dtheta_left, double dtheta_right,
                          const DiffDriveParams& params) {
  return IntegrateArc(start, DiffDriveIncrement(dtheta_left, dtheta_right, params));
}

std::string MotionNoise::Validate() const {
  const std::pair<const char*, double> fields[] = {{"rot_per_rot", rot_per_rot},
                                                   {"rot_per_trans", rot_per_trans},
                                                   {"trans_per_trans", trans_per_trans},
                                                   {"trans_per_rot", trans_per_rot}};
  for (const auto& [name, value] : fields) {
    if (!std::isfinite(value) || value < 0.0) {
      std::ostringstream error;
      error << "motion noise '" << name << "' must be finite and >= 0 (got " << value << ")";
      return error.str();
    }
  }
  return "";
}

const OptionSchema<MotionNoise>& MotionNoise::Schema() {
  static const OptionSchema<MotionNoise> schema =
      OptionSchema<MotionNoise>()
          .Double("rot_per_rot", &MotionNoise::rot_per_rot, Range::Closed(0.0, 10.0),
                  "rad of rotation noise per rad of rotation (alpha1)")
          .Double("rot_per_trans", &MotionNoise::rot_per_trans, Range::Closed(0.0, 10.0),
                  "rad of rotation noise per metre of translation (alpha2)")
          .Double("trans_per_trans", &MotionNoise::trans_per_trans, Range::Closed(0.0, 10.0),
                  "m of translation noise per metre of translation (alpha3)")
          .Double("trans_per_rot", &MotionNoise::trans_per_rot, Range::Closed(0.0, 10.0),
                  "m of translation noise per rad of rotation (alpha4)");
  return schema;
}

OdometryMotionModel::OdometryMotionModel(const MotionNoise& noise) : noise_(noise) {
  const std::string error = noise.Validate();
  if (!error.empty()) throw std::invalid_argument(error);
}

OdometryMotionModel::Decomposed OdometryMotionModel::Decompose(const Pose2D& from, const Pose2D& to) {
  const double dx = to.x - from.x, dy = to.y - from.y;
  Decomposed d{};
  d.trans = std::hypot(dx, dy);
  d.rot1 = d.trans < kMinTranslationForHeading ? 0.0 : AngleDiff(std::atan2(dy, dx), from.theta);
  // A backwards step is a translation with the robot's heading, taken negative: otherwise driving
  // back 5 cm would read as turn 180 deg, drive, turn 180 deg and attract huge rotation noise.
  if (std::abs(d.rot1) > M_PI / 2.0) {
    d.rot1 = NormalizeAngle(d.rot1 + M_PI);
    d.trans = -d.trans;
  }
  d.rot2 = AngleDiff(AngleDiff(to.theta, from.theta), d.rot1);
  return d;
}

Pose2D OdometryMotionModel::Sample(const Pose2D& pose, const Pose2D& odom_from, const Pose2D& odom_to,
                                   std::mt19937_64& rng) const {
  const Decomposed d = Decompose(odom_from, odom_to);
  const double abs_trans = std::abs(d.trans);
  auto gaussian = [&rng](double sigma) {
    if (sigma <= 0.0) return 0.0;
    return std::normal_distribution<double>(0.0, sigma)(rng);
  };
  const double rot1 = d.rot1 - gaussian(noise_.rot_per_rot * std::abs(d.rot1) + noise_.rot_per_trans * abs_trans);
  const double trans = d.trans - gaussian(noise_.trans_per_trans * abs_trans +
                                          noise_.trans_per_rot * (std::abs(d.rot1) + std::abs(d.rot2)));
  const double rot2 = d.rot2 - gaussian(noise_.rot_per_rot * std::abs(d.rot2) + noise_.rot_per_trans * abs_trans);
  const double heading = pose.theta + rot1;
  return {pose.x + trans * std::cos(heading), pose.y + trans * std::sin(heading),
          NormalizeAngle(heading + rot2)};
}

Eigen::Matrix3d OdometryMotionModel::StepCovariance(const Pose2D& odom_from, const Pose2D& odom_to) const {
  const Decomposed d = Decompose(odom_from, odom_to);
  const double abs_trans = std::abs(d.trans);
  const double s_rot1 = noise_.rot_per_rot * std::abs(d.rot1) + noise_.rot_per_trans * abs_trans;
  const double s_trans = noise_.trans_per_trans * abs_trans + noise_.trans_per_rot * (std::abs(d.rot1) + std::abs(d.rot2));
  const double s_rot2 = noise_.rot_per_rot * std::abs(d.rot2) + noise_.rot_per_trans * abs_trans;
  // Step in the frame of odom_from: (t cos r1, t sin r1, r1 + r2); Jacobian w.r.t. (r1, t, r2).
  const double c = std::cos(d.rot1), s = std::sin(d.rot1);
  Eigen::Matrix3d j;
  j << -d.trans * s, c, 0.0,  //
      d.trans * c, s, 0.0,    //
      1.0, 0.0, 1.0;
  const Eigen::Vector3d variances(s_rot1 * s_rot1, s_trans * s_trans, s_rot2 * s_rot2);
  return j * variances.asDiagonal() * j.transpose();
}

}  // namespace sar_slam::core
