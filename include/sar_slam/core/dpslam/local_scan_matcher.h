// Scan-to-local-map matching of each scan against the last few scans, before the particles see it:
// it turns the wheel odometry increment into a laser-corrected increment, so that the particles'
// proposal starts within a few centimetres of the truth and their own scan matching (against their
// own map, dpslam_filter.h) only has to settle the small differences between their hypotheses.
//
// The search is the correlative scan matcher of Olson ("Real-Time Correlative Scan Matching", ICRA
// 2009): a likelihood field rasterised from the window's points (each point stamps a Gaussian of
// the endpoint noise), an exhaustive search over a box of poses around the odometry prediction
// weighted by a prior on the odometry error, then a hill-climbing refinement on the bilinearly
// interpolated field. The exhaustive stage is what makes it robust to the odometry's rotation
// errors, which move far endpoints by more than any local method's basin.
#pragma once

#include "sar_slam/core/common/binary_io.h"
#include "sar_slam/core/common/params.h"
#include "sar_slam/core/geometry/pose2d.h"
#include "sar_slam/core/sensors/laser_scan.h"

#include <Eigen/Core>

#include <deque>
#include <vector>

namespace sar_slam::core {

struct LocalScanMatcherOptions {
  bool enabled = true;
  int window_scans = 30;          ///< scans in the local map
  /// m, cell of the likelihood field. With the finer search below, 2.5 cm cells and sigma 6.25 cm
  /// instead of 5 cm and 5 cm lowered the filter's ATE median over seeds 0-9 on intel from 0.058
  /// to 0.050 m and on the demo bag from 0.050 to 0.030 m, and with the Radish logs' heading drift
  /// taken out from 0.127 to 0.089 m (intel) and 0.47 to 0.34 m (aces). Aces's median rose from
  /// 0.118 to 0.161 m (worst seed 0.27 -> 0.24), and loop5 closed on 34 of seeds 0-39 (36 before;
  /// every one of seeds 0-9), its last scans 1 cm further from the first pass (median). A sigma of
  /// 7.5 cm did better still on the Radish logs but closed loop5 on half its seeds (BENCHMARKS.md,
  /// "the local matcher's field").
  double resolution = 0.025;
  double sigma = 0.0625;          ///< m, endpoint noise of the field's Gaussians
  double max_range = 15.0;        ///< m, longer beams are not used
  int beam_stride = 2;            ///< every n-th beam of the matched scan
  double search_linear = 0.2;     ///< m, half width of the exhaustive search box in x and y
  double search_angular = 0.12;   ///< rad, half width of the search in heading
  double linear_step = 0.025;     ///< m, grid step of the exhaustive search
  double angular_step = 0.005;    ///< rad
  /// Standard deviations of the odometry error prior (per step) the search weighs poses with. The
  /// scan alone is a poorer guide to the step's length than the wheels are (along a corridor it
  /// says little): with 0.15 m / 0.1 rad instead of 0.3 / 0.3 the chain's consecutive error on intel
  /// falls by a third, the filter's ATE median over seeds 0-19 on intel from 0.069 to 0.057 m and
  /// its worst aces seed from 0.69 to 0.26 m; loop5 (real odometry) closes less often, 26 of 40
  /// seeds against 34. Neither value is better on every odometry: with the Radish logs' simulated
  /// heading drift taken out, 0.3 / 0.3 wins on aces and one intel variant and loses on the other
  /// (BENCHMARKS.md, "better odometry").
  double prior_linear_sigma = 0.15;
  double prior_angular_sigma = 0.1;
  /// Below this mean field value (0..1) of the matched beams the match is not trusted and the
  /// odometry prediction is kept (an empty window, a featureless view).
  double min_score = 0.3;
  int min_points = 20;            ///< fewer usable beams: keep the prediction

  static const OptionSchema<LocalScanMatcherOptions>& Schema();
  Status Validate() const { return Schema().Validate(*this); }
};

/// What one Update did.
struct LocalMatchResult {
  Pose2D pose;         ///< the corrected pose (== the prediction when not accepted)
  double score = 0.0;  ///< mean field value of the matched beams at `pose`
  bool accepted = false;
  /// Where the scan alone puts the base: the top of the mean field value without the prior,
  /// climbed from `pose`. Along a direction the scan does not see (a corridor's length) it stays
  /// near `pose`, and `information` is near zero there. == `pose` when not accepted or not asked
  /// for (Update's scan_top).
  Pose2D scan_top;
  /// What the scan alone says about the pose (x, y, heading in the base frame at `scan_top`):
  /// minus the Hessian of the log of the mean field value there, by central differences, its
  /// negative eigenvalues set to zero. Zero when not accepted or not asked for.
  Eigen::Matrix3d information = Eigen::Matrix3d::Zero();
};

class LocalScanMatcher {
 public:
  /// The exhaustive search runs on `threads` threads (the result does not depend on their number).
  /// @throws std::invalid_argument when options.Validate() fails.
  explicit LocalScanMatcher(const LocalScanMatcherOptions& options, int threads = 1);

  /// Matches `scan` (taken with the laser at `mount` on the base) around `predicted` (the base pose
  /// in the matcher's own frame), then adds the scan to the window at the returned pose.
  /// With `scan_top`, an accepted result also carries scan_top and information (a second climb
  /// and a Hessian: what the odometry scale estimate reads); without, they stay at pose and zero.
  LocalMatchResult Update(const LaserScan& scan, const Pose2D& mount, const Pose2D& predicted, bool scan_top = false);

  void Reset() { window_.clear(); }
  /// The window (the only state) for the filter's state files.
  void Save(BinaryWriter& out) const;
  Status Load(BinaryReader& in);
  std::size_t window_size() const { return window_.size(); }

 private:
  // The likelihood field of the window's points over a box of cells.
  struct Field {
    Eigen::Vector2d origin;  // world position of cell (0, 0)'s lower-left corner
    int width = 0, height = 0;
    std::vector<float> values;
    double At(int x, int y) const {
      return (x < 0 || y < 0 || x >= width || y >= height) ? 0.0 : values[static_cast<std::size_t>(y) * width + x];
    }
    double Bilinear(const Eigen::Vector2d& p, double resolution) const;
  };

  void BuildField(const Pose2D& centre, double reach);
  double Score(const std::vector<Eigen::Vector2d>& points, const Pose2D& pose, bool interpolate) const;
  Eigen::Matrix3d ScanInformation(const std::vector<Eigen::Vector2d>& points, const Pose2D& pose) const;

  LocalScanMatcherOptions options_;
  std::deque<std::vector<Eigen::Vector2d>> window_;  // each scan's hit points in the matcher frame
  Field field_;
  int kernel_half_ = 0;  // cells a point's Gaussian reaches on each side (3 sigma)
  int threads_ = 1;
};

}  // namespace sar_slam::core
