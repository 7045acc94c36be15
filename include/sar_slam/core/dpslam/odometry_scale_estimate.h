// The odometry's distance scale estimated online from the local scan matcher's scan tops. Wheels
// of the wrong diameter, a worn or soft tyre and a crawler's tracks slipping on rubble all make the
// odometry's steps too long or too short by a factor that stays put for many metres; the local
// matcher then corrects every step in the same direction, but only in part, because its prior holds
// the prediction (LocalScanMatcher's tests measure how much), and in a corridor it corrects little:
// the view along a corridor says little about the step's length. So a scale error passes into the
// trajectory (BENCHMARKS.md, "the odometry's scale estimated online").
//
// Each accepted local match says how far the prediction was off, without the prior's pull: the top
// of the scan's own objective (LocalMatchResult::scan_top) lies at e from the prediction, and the
// scan's information H there (LocalMatchResult::information) says in which directions e is known.
// The step's scale error k - s (s the scale the prediction used, k the true one) moves the
// prediction by (k - s) v, v the step's translation; the weighted least squares estimate of k over
// the steps is
//   k = sum(w_i s_i + v_i' S_i e_i) / sum(w_i),  w_i = v_i' S_i v_i,
// where e_i is the top's x and y and S_i the scan's information about them with the heading left
// free (H's Schur complement: the odometry's heading errs for other reasons than its scale). So a
// step counts as much as its scan sees along the step, and steps along a blank corridor (where
// e_i is whatever the flat objective left, and S_i is zero along it) count for nothing. A prior of
// weight prior_weight holds the estimate at 1 until the scans have said enough. Older steps fade
// with the distance driven (half_life), so the estimate follows a robot that drives from a floor
// onto rubble; but a scale that changes while a loop is driven maps its two passes with different
// lengths. With half_life 0 every step counts alike for the whole run, so the estimate settles
// and stays. Neither suits every log (BENCHMARKS.md, "the odometry's scale estimated online").
#pragma once

#include "sar_slam/core/common/binary_io.h"
#include "sar_slam/core/common/params.h"
#include "sar_slam/core/common/status.h"
#include "sar_slam/core/geometry/pose2d.h"

#include <Eigen/Core>

namespace sar_slam::core {

struct OdometryScaleOptions {
  /// Scale the odometry's steps by the estimate before the local matcher predicts from them. Off
  /// by default: with the Radish logs' odometry made 5 % too long it takes the ATE median of seeds
  /// 0-4 from 0.082 to 0.050 m (intel) and from 0.333 to 0.141 m (aces), and on aces as logged
  /// from 0.161 to 0.128 m (seeds 0-9). But it broke the malaga loop, real raw odometry, on every
  /// seed tried (0.83 m against 0.08), and two of loop5's seeds 0-39 missed grossly (0.21 and
  /// 0.24 m; it closed on 35, on 34 without, whose misses all lie under 0.113 m). BENCHMARKS.md,
  /// "the odometry's scale estimated online". Turn it on for wheels or tracks known to be off by
  /// percents.
  bool enabled = false;
  /// m of odometry travel after which a step counts half; 0: steps never fade (then malaga closes,
  /// but loop5 misses grossly on 6 of 40 seeds and the demo bag's ATE median doubles).
  double half_life = 20.0;
  /// Weight of the prior (scale 1), in the units of w_i (a scan's information along its step
  /// times the step's length squared).
  double prior_weight = 50.0;
  /// The estimate is held within [min_scale, max_scale]: an odometry further off than that is
  /// broken, not miscalibrated.
  double min_scale = 0.8;
  double max_scale = 1.25;

  static const OptionSchema<OdometryScaleOptions>& Schema();
  Status Validate() const { return Schema().Validate(*this); }
};

class OdometryScaleEstimate {
 public:
  /// @throws std::invalid_argument when options.Validate() fails.
  explicit OdometryScaleEstimate(const OdometryScaleOptions& options);

  /// One accepted local match: the odometry's increment over the step (in the previous base frame),
  /// the scale the prediction used, the scan's own top seen from the prediction
  /// (Between(prediction, scan_top)) and the scan's information about the pose there (x, y,
  /// heading in the base frame).
  void Add(const Pose2D& odometry_step, double used_scale, const Pose2D& scan_offset,
           const Eigen::Matrix3d& scan_information);

  /// The scale to multiply the odometry's translation by (1 before any step; held within bounds).
  double scale() const;
  /// The summed weight of the steps (faded), not counting the prior.
  double weight() const { return weight_; }
  std::size_t steps() const { return steps_; }

  void Save(BinaryWriter& out) const;
  /// Reads what Save wrote; on an error leaves this estimate unchanged.
  Status Load(BinaryReader& in);

 private:
  OdometryScaleOptions options_;
  double weighted_sum_ = 0.0;  // sum of w_i k_i, faded
  double weight_ = 0.0;        // sum of w_i, faded
  std::size_t steps_ = 0;
};

}  // namespace sar_slam::core
