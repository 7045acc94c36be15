// Is the particle weight unbiased at the true pose? On a log with exact poses (a simulation's ground
// truth), each scan's penetration log-likelihood (the dpslam filter's weight, PenetrationModel) is
// taken along the base's heading at the true pose, by central differences, against an evidence map
// built from the same exact poses. An unbiased weight has a mean slope of zero over the log. Which
// scans make the map is the experiment:
//  - kPast: the scans before the weighed one, as the filter has them (incremental SLAM);
//  - kLeaveOneOut: every other scan of the log, before and after (a map seen from both sides);
//  - kLag: the scans before it and the `lag` scans after it.
// The slope divided by the curvature is where one scan's weight alone would put the base: its
// offset along the heading, negative when the weight prefers a pose behind the true one.
#pragma once

#include "sar_slam/core/common/status.h"
#include "sar_slam/core/dpslam/dpslam_filter.h"
#include "sar_slam/core/eval/loop_check.h"
#include "sar_slam/core/geometry/pose2d.h"

#include <cstddef>
#include <string>
#include <vector>

namespace sar_slam::core {

enum class BiasMap { kPast, kLeaveOneOut, kLag };

/// "past", "leave_one_out" or "lag".
std::string ToString(BiasMap map);

struct LikelihoodBiasOptions {
  BiasMap map = BiasMap::kPast;
  std::size_t lag = 0;      ///< kLag: scans after the weighed one in its map (0 is kPast)
  double step = 0.01;       ///< m, half the central difference's baseline
  /// The weight and the map as the filter computes them: its observation model, resolution, usable
  /// ranges, weight_beam_stride and weight_gain.
  DpSlamOptions filter;
};

struct LikelihoodBias {
  std::size_t scans = 0;         ///< scans weighed (each with a map of at least one other scan)
  double slope_mean = 0.0;       ///< d log w / d forward at the true pose, per m, mean over the scans
  double slope_se = 0.0;         ///< its standard error
  double curvature_mean = 0.0;   ///< d² log w / d forward², per m², mean over the scans
  /// Where the scans' summed weight peaks along the heading, m: -slope / curvature.
  double offset() const { return curvature_mean < 0.0 ? -slope_mean / curvature_mean : 0.0; }
};

/// Measures the bias over `scans` taken at the exact base poses `poses` (same length, in time order).
/// @return the result, or an error when the sizes differ, fewer than two scans are given, the step
///         is not above zero or the filter's options are invalid.
Result<LikelihoodBias> MeasureLikelihoodBias(const std::vector<MountedScan>& scans, const std::vector<Pose2D>& poses,
                                             const LikelihoodBiasOptions& options);

/// One line: the map, the scans, the slope with its standard error, the curvature and the offset.
std::string FormatLikelihoodBias(const LikelihoodBiasOptions& options, const LikelihoodBias& bias);

}  // namespace sar_slam::core
