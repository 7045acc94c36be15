// The DP-SLAM particle filter (Eliazar & Parr, IJCAI 2003; DP-SLAM 2.0, ICRA 2004) over the shared
// ancestry grid, with an improved proposal: each particle's odometry sample is refined by scan
// matching against its own view of the map before it is weighted (the technique of Grisetti et al.,
// "Improved Techniques for Grid Mapping with Rao-Blackwellized Particle Filters", T-RO 2007, which
// lets a filter keep the loop with tens of particles instead of thousands).
//
// One step per scan:
//   1. motion: each particle samples its pose from the odometry step (odometry motion model), or
//      with matcher.climb_from_prediction starts from its prediction;
//   2. proposal: hill climbing on an endpoint score (how well the beam ends fall on cells that stop
//      beams in the particle's map) plus the motion prior refines the pose, and the particle is
//      drawn from the Gaussian around the top (from the prediction, copies of one particle, which
//      share pose and map, climb once);
//   3. weight: the DP-SLAM 2.0 penetration likelihood of a subset of the beams at the top;
//   4. resampling (systematic) when the effective sample size falls below a fraction of N; each
//      drawn particle becomes a new leaf of the ancestry tree;
//   5. map update: the tree is pruned, and every particle inserts the scan into its own leaf
//      (copies of one particle, which resampling just drew, insert it once into their parent).
//
// The filter is a template over its map store so that the O(P B) claim can be measured: `Grid` is
// AncestryGrid (DP-SLAM's shared grid; `DpSlamFilter`) or a store that copies a map per particle
// (the baseline of bench/), with everything else shared. A Grid provides resolution(), WorldToCell,
// AddRoot, AddChild, Prune, Write, MakeView -> Grid::View, Find(view, cell), bounds_min/size,
// node_count, entry_count, MemoryBytes and kChildrenSeeWrites (when true, also parent, children and
// cell_count) with AncestryGrid's meaning. The member definitions are in
// dpslam_filter_impl.h, instantiated for AncestryGrid in dpslam_filter.cpp.
#pragma once

#include "sar_slam/core/common/params.h"
#include "sar_slam/core/common/shared_chain.h"
#include "sar_slam/core/dpslam/ancestry_grid.h"
#include "sar_slam/core/dpslam/cell_table.h"
#include "sar_slam/core/dpslam/endpoint_field.h"
#include "sar_slam/core/dpslam/local_scan_matcher.h"
#include "sar_slam/core/dpslam/odometry_scale_estimate.h"
#include "sar_slam/core/dpslam/penetration_model.h"
#include "sar_slam/core/dpslam/prior_floor_estimate.h"
#include "sar_slam/core/dpslam/scan_evidence.h"
#include "sar_slam/core/geometry/stamped_pose2d.h"
#include "sar_slam/core/grid/map_data.h"
#include "sar_slam/core/odometry/diff_drive.h"
#include "sar_slam/core/sensors/laser_scan.h"

#include <cstdint>
#include <istream>
#include <memory>
#include <ostream>
#include <random>
#include <vector>

namespace sar_slam::core {

struct ScanMatcherOptions {
  bool enabled = true;
  double linear_step = 0.02;     ///< m, first step of the hill climbing
  double angular_step = 0.01;    ///< rad, first step
  int refinements = 3;           ///< times the steps are halved after no neighbour improves
  int max_iterations = 30;       ///< bound on the number of moves
  double endpoint_sigma = 0.05;  ///< m, spread of the endpoint score around a cell centre
  /// Use every n-th beam when matching (the climb and its covariance). 1 (every beam, as GMapping
  /// matches) against 2: over seeds 0-19 of intel and aces lower ATE and 10 m error medians on both,
  /// at 1.1-1.3x the CPU (BENCHMARKS.md).
  int beam_stride = 1;
  /// Climb the posterior instead of the endpoint score alone: the endpoints' log field (each point
  /// counted as one weighted beam) plus the log of the motion model's Gaussian around the
  /// particle's odometry prediction, so the climb does not slide along a wall or a corridor.
  bool motion_prior = true;
  double log_field_floor = -3.0;  ///< log field of an endpoint far from every obstacle
  /// Draw each particle from the Gaussian (Laplace) approximation of its posterior around the top
  /// of the climb (GMapping's improved proposal) instead of taking the top itself: along a corridor,
  /// where the scan says nothing, the particles then keep the odometry's spread. Off: the spread
  /// along the travel is what the weight, which prefers a pose toward where its map was seen from
  /// (eval/likelihood_bias.h), selects from, and the trajectories came out 0.6-1.1 % short on the
  /// demo bag. Over seeds 0-19 the top alone gave aces an ATE median of 0.118 m against 0.157 and
  /// both Radish logs a lower 10 m error (intel 0.059 against 0.062), loop5 closed on 36 of seeds
  /// 0-39 against 24; intel's ATE median was 0.059 against 0.057 m, and with the Radish logs'
  /// heading drift taken out both were worse, as were aces and loop5 with the laser turned half a
  /// degree (BENCHMARKS.md, "the draw").
  bool sample_posterior = false;
  /// With sample_posterior: start the climb from the particle's prediction instead of a sample of
  /// the motion model (GMapping's choice). Copies of one particle then climb and weigh once: a
  /// median 0.94x the CPU at 30 particles. Over seeds 0-9 of intel and aces the errors were the
  /// same within their spread with beam_stride 2; with every beam aces's ATE median rises from 0.13
  /// to 0.18 m (BENCHMARKS.md), so off.
  bool climb_from_prediction = false;
  /// With sample_posterior: the scan's curvature is multiplied by this in that Gaussian's
  /// covariance: 1 draws from the tempered posterior the climb maximises; more draws closer to its
  /// top across the walls while leaving the odometry's spread along them. 20 was the best of 1, 6
  /// and 20 on intel and aces seeds 1-3 (BENCHMARKS.md).
  double proposal_sharpness = 20.0;
  /// The climb's field reaches two cells from an obstacle: a particle that comes back to a place
  /// 0.3 m off gets no pull from the scan there. Where the top of the climb has fewer than this
  /// share of its endpoints within that reach (motion_prior), a second climb runs on a wide field
  /// (an obstacle's Gaussian of wide_sigma over wide_reach cells each way), then the usual climb
  /// from its top; the higher posterior of the two tops wins. 0 turns it off. With 0.5 about 1-2 %
  /// of the climbs go wide (5 % more CPU), and loop5 closes on 17 of seeds 0-19 instead of 15, its
  /// worst seed at 0.126 m instead of 0.348; intel's and aces's ATE stay within their seed spread
  /// (BENCHMARKS.md).
  double wide_gate = 0.5;
  double wide_sigma = 0.12;       ///< m, the wide field's spread
  int wide_reach = 4;             ///< cells each way the wide field looks for an obstacle
  static constexpr int kMaxWideReach = kMaxEndpointFieldReach;  ///< the largest wide_reach
  double wide_linear_step = 0.05;   ///< m, first step of the wide climb
  double wide_angular_step = 0.02;  ///< rad, first step of the wide climb
  int wide_refinements = 1;         ///< times the wide climb's steps are halved
  /// Standard deviations added to every step's motion prior (and so to the posterior the particles
  /// are drawn from), in x and y and in heading: they keep its information finite when the robot
  /// stands still, and they act as odometry noise that does not shrink with the step. 1 cm and
  /// sqrt(1e-5) rad (0.18 deg) suit the Radish logs (3 s between scans) and loop5 (real odometry,
  /// 5 Hz, 11 cm steps). On the demo bag's clean simulated odometry (10 Hz, noise proportional to
  /// the distance) they dominate each 5 cm step: fixed, they give the demo's seed 1 an ATE of
  /// 0.235 m. With prior_floor_adaptive (below) they are the ceiling of the floor estimated from
  /// the data, which falls to 1 mm there: 0.082 m (BENCHMARKS.md, "the floor from the data").
  double prior_floor_linear = 0.01;
  double prior_floor_angular = 0.0031622776601683794;
  /// Estimate the floor from the data (prior_floor_estimate.h): the spread of the local matcher's
  /// corrections of the odometry over the last prior_floor_window steps that moved, held between
  /// prior_floor_min_* and prior_floor_*, which it starts from and which are its ceiling. The
  /// corrections measure the raw odometry's error, but the increment the particles start from is
  /// the corrected one: on intel and aces the spread is 1 cm and 0.009 rad, and a fixed 0.0085 rad
  /// floor there raised the ATE medians of seeds 0-9 (intel 0.056 -> 0.062 m, aces 0.161 -> 0.170
  /// m). So the estimate only lowers the floor, for odometry cleaner than the ceiling. On the
  /// Radish logs it stays at the ceiling (the same trajectories to the byte); loop5 closes about
  /// as often.
  bool prior_floor_adaptive = true;
  int prior_floor_window = 200;            ///< corrections the estimate is taken over
  double prior_floor_min_linear = 0.001;   ///< m, the least floor the estimate gives
  double prior_floor_min_angular = 0.000316;  ///< rad

  static const OptionSchema<ScanMatcherOptions>& Schema();
};

struct DpSlamOptions {
  int particles = 30;
  double resolution = 0.05;  ///< m
  /// Resample when the effective sample size falls below this fraction of the particle count.
  double resample_fraction = 0.5;
  /// Beams longer than this are used only as free space up to it (m); 0 = the scan's range_max.
  double max_usable_range = 15.0;
  /// Free space along a no-return beam is cleared up to this distance (m); 0 = not at all.
  double no_return_clear_distance = 4.0;
  int weight_beam_stride = 4;  ///< every n-th beam enters the particle weight
  /// A scan's log-likelihood is divided by this before it enters the weights: the beams of one scan
  /// are not independent (neighbouring beams see the same wall), and counting them as independent
  /// makes the weights overconfident and the filter resample its diversity away (GMapping's ogain).
  double weight_gain = 3.0;
  /// Threads for the per-particle proposal and weight (0: one per core). The result does not
  /// depend on it: each particle's work is independent and its random draws are made before.
  int threads = 0;
  /// Noise of the odometry sample each particle's scan matching starts from.
  MotionNoise motion;
  /// The scan-to-recent-scans matching that corrects the odometry increment first.
  LocalScanMatcherOptions local_matcher;
  /// The odometry's distance scale, estimated from the local matcher's scan tops (off by default).
  OdometryScaleOptions odometry_scale;
  PenetrationModelOptions observation;
  ScanMatcherOptions matcher;

  static const OptionSchema<DpSlamOptions>& Schema();
  Status Validate() const { return Schema().Validate(*this); }
  /// The ranges a scan is used to (max_usable_range, no_return_clear_distance).
  ScanUse Use() const { return {max_usable_range, no_return_clear_distance}; }
  /// The thread count `threads` asks for: itself, or one per core for 0.
  int ResolvedThreads() const;
};

/// One particle as the outside sees it: its pose in the map frame and its normalised weight.
struct WeightedPose {
  Pose2D pose;
  double weight = 0.0;
};

template <typename Grid>
class BasicDpSlamFilter {
 public:
  /// @throws std::invalid_argument when options.Validate() fails.
  BasicDpSlamFilter(const DpSlamOptions& options, std::uint64_t seed);

  /// Processes one scan taken at `odom_pose` (odom -> base_link) with the laser at `mount`.
  void AddScan(const LaserScan& scan, const Pose2D& odom_pose, const Pose2D& mount);

  /// The best particle is the heaviest after the last scan's weighting; when that scan resampled,
  /// a copy of the heaviest parent (BestAfterStep).
  /// The trajectory of the current best particle, one pose per scan processed.
  Trajectory2D BestTrajectory() const;
  /// The map of the current best particle.
  MapData BestMap() const;

  /// The pose of the current best particle (the last pose of BestTrajectory()); identity before
  /// the first scan.
  Pose2D BestPose() const;
  /// Every particle's current pose and normalised weight (empty before the first scan).
  std::vector<WeightedPose> Particles() const;
  /// Writes the filter's whole state (tree, grid, particles with their trajectories, the local
  /// matcher's window, the random engine) so that LoadState continues exactly where this filter is.
  Status SaveState(std::ostream& out) const;
  /// Replaces this filter's state with one SaveState wrote. The particle count and resolution must
  /// equal this filter's options (an error names the mismatch); the other options are this filter's
  /// (a mapping run may go on with retuned noise). On any error the filter is left unchanged.
  Status LoadState(std::istream& in);
  /// Takes `odom_pose` as the odometry at the last processed scan, so the next scan's odometry step
  /// is measured from it. After LoadState the saved run's last odometry pose is that of its own
  /// odometry frame; a driver started again begins a new frame, and the first step would then be
  /// the whole distance the saved run drove. Odometry in any frame rigidly moved from the saved
  /// one continues exactly as the uninterrupted run (only steps enter the filter). No effect
  /// before the first scan.
  void ContinueOdometryFrom(const Pose2D& odom_pose);
  /// Takes over `previous`'s running estimates of the data, the motion prior's floor (its window of
  /// corrections) and the odometry's scale, so a filter that goes on from another's last scan (the
  /// hierarchical variant's next segment) starts from what that one learned, not from the floor's
  /// ceiling and a scale of 1.
  void ContinueEstimatesOf(const BasicDpSlamFilter& previous);

  /// How many scans have been processed.
  std::size_t scans_processed() const { return scans_processed_; }

  const DpSlamOptions& options() const { return options_; }
  std::size_t particle_count() const { return particles_.size(); }
  const Grid& grid() const { return grid_; }
  std::size_t resamplings() const { return resamplings_; }
  /// Particle insertions saved by copies of one particle taking a scan once, through their parent
  /// (the map update); counted since the filter was made or its state loaded.
  std::size_t shared_insertions() const { return shared_insertions_; }
  /// Particle proposals (climb, covariance, weight) saved by copies of one particle taking one
  /// computation; counted like shared_insertions().
  std::size_t shared_proposals() const { return shared_proposals_; }
  /// Proposals whose climb ran the wide field too (matcher.wide_gate); counted like
  /// shared_insertions().
  std::size_t wide_climbs() const;
  double last_effective_sample_size() const { return last_ess_; }
  /// The floor the next step's motion prior gets (matcher.prior_floor_*; estimated from the data
  /// with matcher.prior_floor_adaptive).
  PriorFloor prior_floor() const;
  /// The scale the next step's odometry translation gets (1 with odometry_scale.enabled false).
  double odometry_scale() const { return options_.odometry_scale.enabled ? odometry_scale_.scale() : 1.0; }

 private:
  // A persistent list of poses, shared between particles that descend from one another.
  struct PoseLink {
    StampedPose2D pose;
    mutable std::shared_ptr<const PoseLink> previous;  // mutable for ReleaseChain alone
    ~PoseLink() { ReleaseChain(previous); }
  };
  struct Particle {
    NodeId node = kNoNode;
    Pose2D pose;
    double log_weight = 0.0;
    std::shared_ptr<const PoseLink> trajectory;
  };

  // Scratch tables of one thread's particle steps, kept from scan to scan (cell_table.h).
  struct Scratch {
    CellWindow<float> ratios, fields;
    CellWindow<float> wide_ratios, wide_fields;  // the wide climb's (matcher.wide_gate)
    CellIncrementSums sums;
    std::size_t wide_climbs = 0;
  };

  // The motion model's Gaussian around a particle's odometry prediction, in the world frame.
  struct MotionPrior {
    Pose2D mean;
    Eigen::Matrix3d information;
  };

  // What one particle's scan matching reads of its map this step (endpoint_field.h).
  using MatchCache = EndpointField<Grid>;

  double EndpointScore(MatchCache& cache, const Pose2D& base, const std::vector<Eigen::Vector2d>& points,
                       const Pose2D& mount) const;
  // The endpoints' log field over the gain of as many weighted beams: the scan's part of the
  // posterior the climb maximises.
  double LogFieldScore(MatchCache& cache, const Pose2D& base, const std::vector<Eigen::Vector2d>& points,
                       const Pose2D& mount) const;
  // The share of the endpoints at `base` whose field is above the log field's floor.
  double Support(MatchCache& cache, const Pose2D& base, const std::vector<Eigen::Vector2d>& points,
                 const Pose2D& mount) const;
  MotionPrior PriorOf(const Pose2D& previous, const Pose2D& increment, const Eigen::Matrix3d& step_covariance,
                      const PriorFloor& floor) const;
  // The climb from `start`; with motion_prior it climbs the posterior (and the wide field where
  // matcher.wide_gate says) and, when `covariance` is
  // given, stores there the Laplace covariance of the posterior at the top (the inverse of its
  // curvature: the scan's, from finite differences and clipped to be positive, plus the prior's).
  Pose2D Match(const typename Grid::View& view, const Pose2D& start, const std::vector<Eigen::Vector2d>& points,
               const Pose2D& mount, const MotionPrior& prior, Eigen::Matrix3d* covariance) const;
  double Weight(const typename Grid::View& view, const Pose2D& base, const LaserScan& scan, const Pose2D& mount) const;
  // What the scan adds to a particle's map at `base` (traced without the map, so it runs in
  // parallel); the grid's Accumulate adds it to each particle's view.
  CellIncrements ScanIncrements(const Pose2D& base, const LaserScan& scan, const Pose2D& mount) const;
  // A node the scan goes into, and the particle whose pose it is traced from.
  struct Insertion {
    NodeId node;
    std::size_t particle;
  };
  // Where this step's scan goes: each particle's leaf, except that copies of one particle share
  // their parent (when the grid shows a parent's writes to its children).
  std::vector<Insertion> Insertions() const;
  // For each particle, the first particle of its copy group (same pose, same map: empty leaves
  // below one node), itself when it has no copy; the first computes the group's proposal and weight.
  std::vector<std::size_t> CopyGroups() const;
  ScanUse Use() const { return options_.Use(); }
  int Threads() const;
  Scratch& ThreadScratch() const;
  std::size_t Best() const { return best_; }

  DpSlamOptions options_;
  OdometryMotionModel motion_;
  PenetrationModel observation_;
  std::mt19937_64 rng_;
  LocalScanMatcher local_matcher_;
  Pose2D local_pose_;  // the local matcher's pose of the last scan, in its own frame
  PriorFloorEstimate prior_floor_estimate_;  // from the local matcher's corrections
  OdometryScaleEstimate odometry_scale_;      // from them too
  Grid grid_;
  mutable std::vector<Scratch> scratch_;  // one per thread
  std::vector<Particle> particles_;
  // The particle the estimate is read from (BestAfterStep): after a resampling every weight is
  // equal, so the weights alone no longer say which one it is.
  std::size_t best_ = 0;
  bool initialized_ = false;
  Pose2D last_odom_;
  std::size_t resamplings_ = 0;
  std::size_t shared_insertions_ = 0;
  std::size_t shared_proposals_ = 0;
  std::size_t scans_processed_ = 0;
  double last_ess_ = 0.0;
};

/// DP-SLAM proper: the filter over the shared ancestry grid.
using DpSlamFilter = BasicDpSlamFilter<AncestryGrid>;

}  // namespace sar_slam::core
