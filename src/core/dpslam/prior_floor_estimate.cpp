#include "sar_slam/core/dpslam/prior_floor_estimate.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace sar_slam::core {

PriorFloorEstimate::PriorFloorEstimate(std::size_t window) : window_(std::max<std::size_t>(window, 1)) {}

bool PriorFloorEstimate::Add(const Pose2D& correction, const Pose2D& odometry_step) {
  if (std::hypot(odometry_step.x, odometry_step.y) < kMovedLinear && std::abs(odometry_step.theta) < kMovedAngular) {
    return false;
  }
  corrections_.emplace_back(correction.x, correction.y, correction.theta);
  while (corrections_.size() > window_) corrections_.pop_front();
  return true;
}

Eigen::Vector3d PriorFloorEstimate::Spread() const {
  Eigen::Vector3d spread = Eigen::Vector3d::Zero();
  if (corrections_.empty()) return spread;
  std::vector<double> magnitudes(corrections_.size());
  for (int axis = 0; axis < 3; ++axis) {
    for (std::size_t i = 0; i < corrections_.size(); ++i) magnitudes[i] = std::abs(corrections_[i](axis));
    // The upper median of an even count: no average, so the result is one of the corrections.
    const auto middle = magnitudes.begin() + static_cast<std::ptrdiff_t>(magnitudes.size() / 2);
    std::nth_element(magnitudes.begin(), middle, magnitudes.end());
    spread(axis) = 1.4826 * *middle;
  }
  return spread;
}

PriorFloor PriorFloorEstimate::Floor(const PriorFloor& lowest, const PriorFloor& highest) const {
  if (corrections_.size() < kMinCorrections) return highest;
  const Eigen::Vector3d spread = Spread();
  return {std::clamp(std::max(spread.x(), spread.y()), lowest.linear, highest.linear),
          std::clamp(spread.z(), lowest.angular, highest.angular)};
}

void PriorFloorEstimate::Save(BinaryWriter& out) const {
  out.Put<std::uint64_t>(corrections_.size());
  for (const Eigen::Vector3d& c : corrections_) {
    out.Put(c.x());
    out.Put(c.y());
    out.Put(c.z());
  }
}

Status PriorFloorEstimate::Load(BinaryReader& in) {
  std::deque<Eigen::Vector3d> corrections(in.GetCount("prior floor corrections", 1u << 20));
  for (Eigen::Vector3d& c : corrections) {
    c.x() = in.Get<double>("prior floor correction");
    c.y() = in.Get<double>("prior floor correction");
    c.z() = in.Get<double>("prior floor correction");
  }
  if (in.failed()) return in.status();
  while (corrections.size() > window_) corrections.pop_front();
  corrections_ = std::move(corrections);
  return Status::Ok();
}

}  // namespace sar_slam::core
