#include "sar_slam/core/eval/trajectory_error.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>

namespace sar_slam::core {

std::vector<MatchedPose> MatchByStamp(const Trajectory2D& reference, const Trajectory2D& estimate, double max_dt) {
  Trajectory2D sorted = estimate;
  std::stable_sort(sorted.begin(), sorted.end(),
                   [](const StampedPose2D& a, const StampedPose2D& b) { return a.stamp < b.stamp; });
  std::vector<MatchedPose> matches;
  for (std::size_t r = 0; r < reference.size(); ++r) {
    const StampedPose2D& ref = reference[r];
    const auto it = std::lower_bound(sorted.begin(), sorted.end(), ref.stamp,
                                     [](const StampedPose2D& p, double t) { return p.stamp < t; });
    const StampedPose2D* best = nullptr;
    if (it != sorted.end()) best = &*it;
    if (it != sorted.begin()) {
      // Of poses that share a stamp, the first in the file (the sort is stable).
      auto before = it - 1;
      while (before != sorted.begin() && (before - 1)->stamp == before->stamp) --before;
      if (best == nullptr || ref.stamp - before->stamp <= best->stamp - ref.stamp) best = &*before;
    }
    if (best != nullptr && std::abs(best->stamp - ref.stamp) <= max_dt) {
      matches.push_back({ref, *best, r});
    }
  }
  return matches;
}

std::size_t CountBackwardStamps(const Trajectory2D& trajectory) {
  std::size_t backward = 0;
  for (std::size_t k = 1; k < trajectory.size(); ++k) backward += trajectory[k].stamp < trajectory[k - 1].stamp ? 1 : 0;
  return backward;
}

std::size_t CountRepeatedStamps(const Trajectory2D& trajectory) {
  std::vector<double> stamps;
  for (const StampedPose2D& p : trajectory) stamps.push_back(p.stamp);
  std::sort(stamps.begin(), stamps.end());
  std::size_t repeated = 0;
  for (std::size_t k = 1; k < stamps.size(); ++k) repeated += stamps[k] == stamps[k - 1] ? 1 : 0;
  return repeated;
}

ErrorStats ComputeStats(const std::vector<double>& values) {
  ErrorStats s;
  s.count = values.size();
  if (values.empty()) return s;
  s.mean = std::accumulate(values.begin(), values.end(), 0.0) / values.size();
  double sq = 0.0;
  for (double v : values) sq += (v - s.mean) * (v - s.mean);
  s.stddev = std::sqrt(sq / values.size());
  return s;
}

Pose2D AlignRigid2D(const std::vector<Eigen::Vector2d>& reference, const std::vector<Eigen::Vector2d>& estimate) {
  const std::size_t n = std::min(reference.size(), estimate.size());
  if (n == 0) return {};
  Eigen::Vector2d mr = Eigen::Vector2d::Zero(), me = Eigen::Vector2d::Zero();
  for (std::size_t k = 0; k < n; ++k) {
    mr += reference[k];
    me += estimate[k];
  }
  mr /= static_cast<double>(n);
  me /= static_cast<double>(n);
  // The rotation maximising Σ (r_k · R e_k): angle atan2(Σ e × r, Σ e · r) of the centred points.
  double dot = 0.0, cross = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Vector2d r = reference[k] - mr, e = estimate[k] - me;
    dot += e.dot(r);
    cross += e.x() * r.y() - e.y() * r.x();
  }
  const double theta = (dot == 0.0 && cross == 0.0) ? 0.0 : std::atan2(cross, dot);
  const Pose2D rotation(0.0, 0.0, theta);
  const Eigen::Vector2d t = mr - rotation * me;
  return {t.x(), t.y(), theta};
}

namespace {

void RelationError(const MatchedPose& a, const MatchedPose& b, std::vector<double>* trans, std::vector<double>* rot) {
  const Pose2D ref = Between(a.reference.pose, b.reference.pose);
  const Pose2D est = Between(a.estimate.pose, b.estimate.pose);
  const Pose2D error = Between(ref, est);
  trans->push_back(std::hypot(error.x, error.y));
  rot->push_back(std::abs(error.theta) * 180.0 / M_PI);
}

}  // namespace

TrajectoryError EvaluateTrajectory(const Trajectory2D& reference, const Trajectory2D& estimate, double max_dt,
                                   double far_distance) {
  TrajectoryError out;
  out.reference_poses = reference.size();
  out.far_distance = far_distance;
  out.repeated_reference_stamps = CountRepeatedStamps(reference);
  out.repeated_estimate_stamps = CountRepeatedStamps(estimate);
  out.backward_reference_stamps = CountBackwardStamps(reference);
  // Consecutive poses and path lengths follow the reference as given: the order the robot drove
  // it in, which a log's stamps can contradict in places (intel's 4 scans).
  const std::vector<MatchedPose> m = MatchByStamp(reference, estimate, max_dt);
  out.matched = m.size();
  if (m.empty()) return out;

  std::vector<Eigen::Vector2d> ref_points, est_points;
  for (const MatchedPose& p : m) {
    ref_points.push_back(p.reference.pose.translation());
    est_points.push_back(p.estimate.pose.translation());
  }
  out.alignment = AlignRigid2D(ref_points, est_points);
  double sq = 0.0;
  for (std::size_t k = 0; k < m.size(); ++k) sq += (ref_points[k] - out.alignment * est_points[k]).squaredNorm();
  out.ate_rmse = std::sqrt(sq / m.size());

  std::vector<double> trans, rot;
  for (std::size_t k = 1; k < m.size(); ++k) RelationError(m[k - 1], m[k], &trans, &rot);
  out.consecutive_translation = ComputeStats(trans);
  out.consecutive_rotation_deg = ComputeStats(rot);

  // Reference path length from the first reference pose, along every one of them (a pose the
  // estimate lacks is still on the path), so pairs are found by a moving pointer.
  std::vector<double> path(reference.size(), 0.0);
  for (std::size_t k = 1; k < reference.size(); ++k) {
    path[k] = path[k - 1] + (reference[k].pose.translation() - reference[k - 1].pose.translation()).norm();
  }
  std::vector<double> along;
  for (const MatchedPose& p : m) along.push_back(path[p.reference_index]);
  trans.clear();
  rot.clear();
  std::size_t j = 0;
  for (std::size_t i = 0; i < m.size(); ++i) {
    j = std::max(j, i + 1);
    while (j < m.size() && along[j] - along[i] < far_distance) ++j;
    if (j >= m.size()) break;
    RelationError(m[i], m[j], &trans, &rot);
  }
  out.far_translation = ComputeStats(trans);
  out.far_rotation_deg = ComputeStats(rot);
  return out;
}

std::string FormatTrajectoryError(const TrajectoryError& e) {
  // A figure over nothing is NaN, printed "nan", so no script reads it as a perfect score.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto mean = [nan](const ErrorStats& s) { return s.count > 0 ? s.mean : nan; };
  const auto spread = [nan](const ErrorStats& s) { return s.count > 0 ? s.stddev : nan; };
  const double ate = e.matched > 0 ? e.ate_rmse : nan;
  char buffer[1024];
  std::snprintf(buffer, sizeof(buffer),
                "matched poses           %zu of %zu reference poses\n"
                "ATE (RMSE, aligned)     %.4f m  (alignment x %.3f y %.3f yaw %.3f deg)\n"
                "relation, consecutive   %.4f +- %.4f m   %.3f +- %.3f deg   (%zu pairs)\n"
                "relation, %4.1f m        %.4f +- %.4f m   %.3f +- %.3f deg   (%zu pairs)\n"
                "RESULT ate=%.4f rel=%.4f far=%.4f matched=%zu/%zu\n",
                e.matched, e.reference_poses, ate, e.alignment.x, e.alignment.y, e.alignment.theta * 180.0 / M_PI,
                mean(e.consecutive_translation), spread(e.consecutive_translation), mean(e.consecutive_rotation_deg),
                spread(e.consecutive_rotation_deg), e.consecutive_translation.count, e.far_distance,
                mean(e.far_translation), spread(e.far_translation), mean(e.far_rotation_deg), spread(e.far_rotation_deg),
                e.far_translation.count, ate, mean(e.consecutive_translation), mean(e.far_translation), e.matched,
                e.reference_poses);
  return buffer;
}

}  // namespace sar_slam::core
