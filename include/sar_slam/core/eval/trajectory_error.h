// Trajectory accuracy against a reference: absolute trajectory error after the best rigid
// alignment (Sturm et al., "A Benchmark for the Evaluation of RGB-D SLAM Systems", IROS 2012) and
// relation errors of pose pairs (Kümmerle et al., "On Measuring the Accuracy of SLAM Algorithms",
// Autonomous Robots 2009), for planar trajectories.
#pragma once

#include "sar_slam/core/geometry/stamped_pose2d.h"

#include <string>
#include <vector>

namespace sar_slam::core {

/// A reference pose and the estimated pose matched to it.
struct MatchedPose {
  StampedPose2D reference;
  StampedPose2D estimate;
  std::size_t reference_index = 0;  ///< the reference pose's place in the reference as given
};

/// Matches each reference pose to the estimated pose with the nearest stamp, if that is within
/// `max_dt` seconds (inclusive; an offset of exactly max_dt between stamps near 1.7e9 s can round
/// either way in a double); of estimated poses that share a stamp, the first in `estimate`.
/// Neither input needs to be sorted; the result is in reference order.
std::vector<MatchedPose> MatchByStamp(const Trajectory2D& reference, const Trajectory2D& estimate,
                                      double max_dt = 0.05);

/// How many poses of `trajectory` share their stamp with another one (the second and later of
/// each stamp): with them the pose at a stamp is ambiguous.
std::size_t CountRepeatedStamps(const Trajectory2D& trajectory);
/// How many poses of `trajectory` have a stamp older than the pose before them.
std::size_t CountBackwardStamps(const Trajectory2D& trajectory);

/// Mean and standard deviation (population) of a set of errors; zero for an empty set (count 0
/// says there is no figure).
struct ErrorStats {
  double mean = 0.0;
  double stddev = 0.0;
  std::size_t count = 0;
};
ErrorStats ComputeStats(const std::vector<double>& values);

struct TrajectoryError {
  std::size_t matched = 0;
  std::size_t reference_poses = 0;
  /// RMSE of the positions after the rigid SE(2) alignment of the estimate onto the reference.
  double ate_rmse = 0.0;
  Pose2D alignment;  ///< maps estimate coordinates into reference coordinates
  /// Relation errors of consecutive matched poses: translation norm (m), |rotation| (deg).
  ErrorStats consecutive_translation;
  ErrorStats consecutive_rotation_deg;
  /// Relation errors of pairs (i, j), j the first matched pose whose reference path length from i is
  /// at least `far_distance` metres. The path length is measured along every reference pose, the
  /// unmatched ones included.
  double far_distance = 10.0;
  ErrorStats far_translation;
  ErrorStats far_rotation_deg;
  /// Poses whose stamp repeats an earlier one's (CountRepeatedStamps).
  std::size_t repeated_reference_stamps = 0;
  std::size_t repeated_estimate_stamps = 0;
  /// Reference poses older than the one before them (CountBackwardStamps).
  std::size_t backward_reference_stamps = 0;
};

/// Evaluates an estimate. The matching takes either trajectory in any order; the relations
/// (consecutive pairs, path length) follow the reference in its given order, the order it was
/// driven in. @param far_distance path length of the long relations (10 m in the issue).
TrajectoryError EvaluateTrajectory(const Trajectory2D& reference, const Trajectory2D& estimate,
                                   double max_dt = 0.05, double far_distance = 10.0);

/// The rigid transform T minimising Σ |ref_k - T est_k|² over the positions (the 2-D case of Horn's
/// closed form). Fewer than two points give the translation between the means only.
Pose2D AlignRigid2D(const std::vector<Eigen::Vector2d>& reference, const std::vector<Eigen::Vector2d>& estimate);

/// The report evaluate_trajectory prints, ending with
/// `RESULT ate=<m> rel=<m> far=<m> matched=<n>/<total>`; a figure with nothing to measure (no
/// match, no pair) is `nan`, never a perfect-looking 0.
std::string FormatTrajectoryError(const TrajectoryError& error);

}  // namespace sar_slam::core
