// Hierarchical DP-SLAM (Eliazar & Parr, "Hierarchical Linear/Constant Time SLAM Using Particle
// Filters for Dense Maps", NIPS 2005): two particle filters stacked.
//
// Low level: a fresh DP-SLAM filter (dpslam_filter.h, N_low particles) runs over each trajectory
// segment of K scans or D metres of odometry, starting at the segment's start pose with an empty map
// (and, with `carry_estimates`, with the last segment's estimates of the motion prior's floor and
// the odometry's scale). Over so short a stretch it is accurate, but what is left of its error, the
// segment's drift, accumulates from segment to segment.
//
// High level: N_high particles, each a chain of segments over its own map in one shared ancestry
// grid (the same tree and pruning as the low level, one node per high-level particle). When a
// segment ends, the low level's best trajectory is handed up and every high-level particle samples a
// drift of it: a perturbation of the end pose's position and heading with a standard deviation
// proportional to the segment's length and rotation, spread linearly along the segment's poses
// (SpreadDrift). With `match_drift` (the default) that sample only starts a climb: the particle's
// drift is the top of the segment's posterior in its own map (the endpoint field of every segment
// scan at the drifted poses, plus the drift's Gaussian prior), the improved proposal the flat
// filter uses per scan (dpslam_filter.h), here per segment. Blind samples, as in the paper, need
// far more than tens of particles to land within a cell of the walls. Each particle is weighted by
// the penetration likelihood of the segment's scans (a subset of beams, over `weight_gain`) in its
// map at its drifted poses; the particles are resampled (systematic) when
// the effective sample size falls below a fraction of N_high, and each survivor inserts the
// segment's scans into its map. The paper's point is that the high level corrects the drift the low
// level leaves while costing only N_high map updates per scan, and that a segment's low-level
// particles and map are discarded once it ends.
//
// Consecutive segments share one scan: the scan that ends a segment also starts the next one (as its
// low-level filter's first scan, at the identity), so every step between two poses of the output is
// estimated by a low-level filter, never by raw odometry.
//
// The output trajectory is the best high-level particle's chain of perturbed segments, then the
// current (unfinished) segment's low-level best poses composed onto its end.
#pragma once

#include "sar_slam/core/common/params.h"
#include "sar_slam/core/common/shared_chain.h"
#include "sar_slam/core/dpslam/ancestry_grid.h"
#include "sar_slam/core/dpslam/cell_table.h"
#include "sar_slam/core/dpslam/dpslam_filter.h"
#include "sar_slam/core/dpslam/penetration_model.h"
#include "sar_slam/core/dpslam/scan_evidence.h"
#include "sar_slam/core/geometry/stamped_pose2d.h"
#include "sar_slam/core/grid/map_data.h"
#include "sar_slam/core/sensors/laser_scan.h"

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <random>
#include <vector>

namespace sar_slam::core {

/// The drift one high-level particle samples for a segment of path length L (m, the low-level
/// trajectory's) and total rotation R (rad, Σ|Δθ|): zero-mean Gaussian, independent in x and y (in
/// the segment start's frame) with σ = trans_per_metre L + trans_per_rad R, and in heading with
/// σ = rot_per_metre L + rot_per_rad R.
/// The defaults are half of what blind sampling needed (0.02, 0.01, 0.005, 0.01): a climbed drift
/// needs the prior only to hold it near the segment where the map says little. Halving again
/// lowered intel's and aces's ATE medians further but let loop5, with real odometry, miss
/// (BENCHMARKS.md, "the drift climb").
struct DriftNoiseOptions {
  double trans_per_metre = 0.01;
  double trans_per_rad = 0.005;
  double rot_per_metre = 0.0025;
  double rot_per_rad = 0.005;

  static const OptionSchema<DriftNoiseOptions>& Schema();
};

struct HierarchicalDpSlamOptions {
  /// Whether the `dpslam` pipeline runs this filter instead of the flat one (read by the pipeline
  /// factory; the filter itself ignores it).
  bool enabled = false;
  /// A segment ends after this many new scans ...
  int segment_scans = 25;
  /// ... or once the odometry has travelled this far (m), whichever comes first; 0 = scans only.
  double segment_distance = 5.0;
  /// N_low: the particles of each segment's low-level filter (the dpslam section's `particles`
  /// stays the flat filter's); 0 = the dpslam section's.
  int low_particles = 10;
  int high_particles = 20;
  /// Resample the high level when its effective sample size falls below this fraction of N_high.
  double resample_fraction = 0.5;
  /// Every n-th beam of every segment scan enters the high-level weight.
  int weight_beam_stride = 8;
  /// The segment's log-likelihood is divided by this before it enters the weights (the flat
  /// filter's weight_gain: neighbouring beams are not independent). 1 until the drift climb came.
  double weight_gain = 3.0;
  /// Climb each particle's drift sample to the top of the segment's posterior in its map (the flat
  /// filter's matcher steps, sigma and floor) instead of keeping the blind sample.
  bool match_drift = true;
  /// Every n-th beam of each segment scan enters that climb.
  int match_beam_stride = 2;
  /// Each segment's low-level filter starts from the last one's estimates of the motion prior's
  /// floor and the odometry's scale (DpSlamFilter::ContinueEstimatesOf) instead of afresh.
  bool carry_estimates = true;
  DriftNoiseOptions drift;

  static const OptionSchema<HierarchicalDpSlamOptions>& Schema();
  Status Validate() const { return Schema().Validate(*this); }
};

/// A segment's relative poses (in the frame of its start; the first is normally the identity) with
/// the drift `delta` spread linearly along them: pose i turns by f_i delta.theta, its position is
/// rotated by f_i delta.theta about the first pose's and then moved by f_i (delta.x, delta.y), where
/// f_i is the fraction of the segment's path length travelled at pose i (0 at the first pose, 1 at
/// the last). The rotation is the first-order effect of a heading drift on the path: a heading
/// error accrued along the segment swings the positions after it. A segment that does not translate uses the fraction of its
/// rotation, one that does not move at all the fraction of its poses. Empty in, empty out.
std::vector<Pose2D> SpreadDrift(const std::vector<Pose2D>& segment, const Pose2D& delta);
/// The fractions f_i SpreadDrift spreads the drift by, for a segment.
std::vector<double> DriftFractions(const std::vector<Pose2D>& segment);
/// SpreadDrift with the segment's DriftFractions computed once (a climb spreads many drifts).
std::vector<Pose2D> SpreadDrift(const std::vector<Pose2D>& segment, const std::vector<double>& fractions,
                                const Pose2D& delta);

class HierarchicalDpSlam {
 public:
  /// `low` configures each segment's low-level filter (with options.low_particles particles unless
  /// that is 0) and supplies the resolution, ranges and penetration model of the high-level maps.
  /// @throws std::invalid_argument when low.Validate() or options.Validate() fails.
  HierarchicalDpSlam(const DpSlamOptions& low, const HierarchicalDpSlamOptions& options, std::uint64_t seed);

  /// Processes one scan taken at `odom_pose` (odom -> base_link) with the laser at `mount`.
  void AddScan(const LaserScan& scan, const Pose2D& odom_pose, const Pose2D& mount);

  /// The best high-level particle's trajectory, then the current segment's; one pose per scan.
  Trajectory2D BestTrajectory() const;
  /// The best high-level particle's map with the current segment's scans added at the poses
  /// BestTrajectory() gives them.
  MapData BestMap() const;
  /// The last pose of BestTrajectory(); identity before the first scan.
  Pose2D BestPose() const;
  /// Every high-level particle's current pose (its chain's end followed by the current segment's
  /// best low-level pose) and normalised weight; empty before the first scan.
  std::vector<WeightedPose> Particles() const;

  std::size_t scans_processed() const { return scans_processed_; }
  /// Segments handed up to the high level so far.
  std::size_t segments() const { return segments_; }
  std::size_t resamplings() const { return resamplings_; }
  double last_effective_sample_size() const { return last_ess_; }
  const AncestryGrid& grid() const { return grid_; }
  std::size_t particle_count() const { return particles_.size(); }

 private:
  // A persistent list of segments, shared between high-level particles that descend from one another.
  struct SegmentLink {
    Trajectory2D poses;
    mutable std::shared_ptr<const SegmentLink> previous;  // mutable for ReleaseChain alone
    ~SegmentLink() { ReleaseChain(previous); }
  };
  struct Particle {
    NodeId node = kNoNode;
    Pose2D pose;  // where the particle's chain ends: the current segment's start
    double log_weight = 0.0;
    std::shared_ptr<const SegmentLink> chain;
  };
  struct SegmentScan {
    LaserScan scan;
    Pose2D mount;
  };

  // Scratch windows of one thread's drift climbs, kept from segment to segment (cell_table.h).
  struct Scratch {
    CellWindow<float> ratios, fields;
  };

  void StartSegment(const LaserScan& scan, const Pose2D& odom_pose, const Pose2D& mount);
  void CloseSegment();
  // The drift's standard deviations (position, heading) for a segment (DriftNoiseOptions).
  Eigen::Vector2d DriftSigma(const std::vector<Pose2D>& segment) const;
  Pose2D SampleDrift(const Eigen::Vector2d& sigma);
  // The top of the segment's posterior over the drift in the map of `particle`, climbed from `start`.
  Pose2D MatchDrift(const Particle& particle, const std::vector<Pose2D>& segment, const std::vector<double>& fractions,
                    const Eigen::Vector2d& sigma, const std::vector<std::vector<Eigen::Vector2d>>& points,
                    const Pose2D& start) const;
  int Threads() const;
  std::size_t Best() const { return best_; }
  // The current segment's low-level best poses after its first (shared) one, relative to its start.
  std::vector<Pose2D> OpenSegmentPoses() const;

  DpSlamOptions low_options_;
  HierarchicalDpSlamOptions options_;
  ScanUse use_;
  PenetrationModel observation_;
  std::mt19937_64 rng_;
  AncestryGrid grid_;
  std::vector<Particle> particles_;
  std::size_t best_ = 0;  // the particle the estimate is read from (BestAfterStep)
  mutable std::vector<Scratch> scratch_;  // one per thread

  std::unique_ptr<DpSlamFilter> low_;
  std::vector<SegmentScan> segment_;  // the current segment's scans, the shared first one included
  Pose2D segment_odom_start_;
  Pose2D last_odom_;
  double segment_odom_path_ = 0.0;

  std::size_t scans_processed_ = 0;
  std::size_t segments_ = 0;
  std::size_t resamplings_ = 0;
  double last_ess_ = 0.0;
};

}  // namespace sar_slam::core
