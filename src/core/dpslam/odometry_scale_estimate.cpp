#include "sar_slam/core/dpslam/odometry_scale_estimate.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace sar_slam::core {

const OptionSchema<OdometryScaleOptions>& OdometryScaleOptions::Schema() {
  using O = OdometryScaleOptions;
  static const OptionSchema<O> schema =
      OptionSchema<O>()
          .Bool("enabled", &O::enabled, "scale the odometry's steps by the scale estimated from the local matches")
          .Double("half_life", &O::half_life, Range::Closed(0.0, 1e6),
                  "odometry travel after which a step counts half, m; 0: steps never fade")
          .Double("prior_weight", &O::prior_weight, Range::AtLeast(0.0), "weight of the prior scale 1")
          .Double("min_scale", &O::min_scale, Range::OpenClosed(0.0, 1.0), "least scale the estimate gives")
          .Double("max_scale", &O::max_scale, Range::Closed(1.0, 10.0), "largest scale the estimate gives");
  return schema;
}

OdometryScaleEstimate::OdometryScaleEstimate(const OdometryScaleOptions& options) : options_(options) {
  const Status status = options_.Validate();
  if (!status.ok()) throw std::invalid_argument("invalid odometry scale options: " + status.message());
}

void OdometryScaleEstimate::Add(const Pose2D& odometry_step, double used_scale, const Pose2D& scan_offset,
                                const Eigen::Matrix3d& scan_information) {
  // The step's translation seen from the predicted pose (the prediction turned by the step's
  // heading change after moving).
  const double length = std::hypot(odometry_step.x, odometry_step.y);
  if (length <= 0.0) return;
  const double c = std::cos(odometry_step.theta), s = std::sin(odometry_step.theta);
  const Eigen::Vector2d v(c * odometry_step.x + s * odometry_step.y, -s * odometry_step.x + c * odometry_step.y);
  const Eigen::Vector2d e(scan_offset.x, scan_offset.y);
  // The heading is a nuisance here (the odometry's heading errs for other reasons than its scale):
  // the scan's information about x and y with the heading left free is the Schur complement.
  const double heading = scan_information(2, 2);
  Eigen::Matrix2d position = scan_information.topLeftCorner<2, 2>();
  if (heading > 0.0) position -= scan_information.topRightCorner<2, 1>() * scan_information.bottomLeftCorner<1, 2>() / heading;
  const double w = v.dot(position * v);
  if (!(w > 0.0) || !std::isfinite(w)) return;
  const double fade = options_.half_life > 0.0 ? std::pow(0.5, length / options_.half_life) : 1.0;
  weighted_sum_ = fade * weighted_sum_ + w * used_scale + v.dot(position * e);
  weight_ = fade * weight_ + w;
  ++steps_;
}

double OdometryScaleEstimate::scale() const {
  const double total = weight_ + options_.prior_weight;
  if (!(total > 0.0)) return 1.0;
  return std::clamp((weighted_sum_ + options_.prior_weight) / total, options_.min_scale, options_.max_scale);
}

void OdometryScaleEstimate::Save(BinaryWriter& out) const {
  out.Put(weighted_sum_);
  out.Put(weight_);
  out.Put<std::uint64_t>(steps_);
}

Status OdometryScaleEstimate::Load(BinaryReader& in) {
  const double weighted_sum = in.Get<double>("odometry scale sum");
  const double weight = in.Get<double>("odometry scale weight");
  const auto steps = in.Get<std::uint64_t>("odometry scale steps");
  if (in.failed()) return in.status();
  if (!std::isfinite(weighted_sum) || !std::isfinite(weight) || weight < 0.0) {
    return Status::Error("the odometry scale estimate in the state is not a finite, non-negative weight");
  }
  weighted_sum_ = weighted_sum;
  weight_ = weight;
  steps_ = static_cast<std::size_t>(steps);
  return Status::Ok();
}

}  // namespace sar_slam::core
