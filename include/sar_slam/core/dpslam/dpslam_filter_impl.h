// The member definitions of BasicDpSlamFilter (dpslam_filter.h). Include this only where the
// filter is instantiated for a map store: dpslam_filter.cpp (AncestryGrid) and the map-copy
// baseline's source.
#pragma once

#include "sar_slam/core/dpslam/dpslam_filter.h"
#include "sar_slam/core/dpslam/clipped_information.h"
#include "sar_slam/core/dpslam/floored_log_sum.h"
#include "sar_slam/core/dpslam/resampling.h"
#include "sar_slam/core/dpslam/scan_evidence.h"

#include <Eigen/Cholesky>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <unordered_map>

namespace sar_slam::core {

namespace dpslam_detail {

inline const DpSlamOptions& Validated(const DpSlamOptions& options) {
  const Status status = options.Validate();
  if (!status.ok()) throw std::invalid_argument("invalid DP-SLAM options: " + status.message());
  return options;
}

}  // namespace dpslam_detail

template <typename Grid>
BasicDpSlamFilter<Grid>::BasicDpSlamFilter(const DpSlamOptions& options, std::uint64_t seed)
    : options_(dpslam_detail::Validated(options)),
      motion_(options.motion),
      observation_(options.observation),
      rng_(seed),
      local_matcher_(options.local_matcher, Threads()),
      prior_floor_estimate_(static_cast<std::size_t>(options.matcher.prior_floor_window)),
      odometry_scale_(options.odometry_scale),
      grid_(options.resolution),
      scratch_(static_cast<std::size_t>(Threads())) {}

template <typename Grid>
double BasicDpSlamFilter<Grid>::EndpointScore(MatchCache& cache, const Pose2D& base,
                                              const std::vector<Eigen::Vector2d>& points, const Pose2D& mount) const {
  double score = 0.0;
  ForEachMatchPoint(base, points, mount, [&](const Eigen::Vector2d& end) { score += cache.Field(end); });
  return score;
}

template <typename Grid>
double BasicDpSlamFilter<Grid>::LogFieldScore(MatchCache& cache, const Pose2D& base,
                                              const std::vector<Eigen::Vector2d>& points, const Pose2D& mount) const {
  // Each point stands for matcher.beam_stride beams, as each weighted beam for weight_beam_stride.
  return LogFieldTotal(cache, base, points, mount, options_.matcher.log_field_floor) * options_.matcher.beam_stride /
         (options_.weight_gain * options_.weight_beam_stride);
}

template <typename Grid>
double BasicDpSlamFilter<Grid>::Support(MatchCache& cache, const Pose2D& base,
                                        const std::vector<Eigen::Vector2d>& points, const Pose2D& mount) const {
  if (points.empty()) return 0.0;
  const double floor_field = std::exp(options_.matcher.log_field_floor);
  std::size_t reached = 0;
  ForEachMatchPoint(base, points, mount, [&](const Eigen::Vector2d& end) {
    if (cache.Field(end) > floor_field) ++reached;
  });
  return static_cast<double>(reached) / static_cast<double>(points.size());
}

template <typename Grid>
typename BasicDpSlamFilter<Grid>::MotionPrior BasicDpSlamFilter<Grid>::PriorOf(
    const Pose2D& previous, const Pose2D& increment, const Eigen::Matrix3d& step_covariance,
    const PriorFloor& floor_sigma) const {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  rotation.topLeftCorner<2, 2>() = Eigen::Rotation2Dd(previous.theta).toRotationMatrix();
  // The floor keeps the information finite when the robot stands still (matcher.prior_floor_*).
  const double fl = floor_sigma.linear, fa = floor_sigma.angular;
  const Eigen::Matrix3d floor = Eigen::Vector3d(fl * fl, fl * fl, fa * fa).asDiagonal();
  return {previous * increment, (rotation * step_covariance * rotation.transpose() + floor).inverse()};
}

template <typename Grid>
Pose2D BasicDpSlamFilter<Grid>::Match(const typename Grid::View& view, const Pose2D& start,
                                      const std::vector<Eigen::Vector2d>& points, const Pose2D& mount,
                                      const MotionPrior& prior, Eigen::Matrix3d* covariance) const {
  // The windows cover the scan's ends at the start pose, and a metre around them for the climb.
  const Pose2D sensor = start * mount;
  const double res = options_.resolution;
  CellBox box(sensor.translation());
  for (const Eigen::Vector2d& p : points) box.Add(sensor * p);
  const LatticeCell min = box.Min(1.0, res), max = box.Max(1.0, res);
  Scratch& scratch = ThreadScratch();
  const ScanMatcherOptions& o = options_.matcher;
  MatchCache cache(grid_, view, res, scratch.ratios, scratch.fields, min, max, 1, o.endpoint_sigma);
  const auto log_prior = [&](const Pose2D& p) {
    const Eigen::Vector3d d(p.x - prior.mean.x, p.y - prior.mean.y, NormalizeAngle(p.theta - prior.mean.theta));
    return -0.5 * d.dot(prior.information * d);
  };
  const auto objective = [&](const Pose2D& p) {
    return o.motion_prior ? LogFieldScore(cache, p, points, mount) + log_prior(p) : EndpointScore(cache, p, points, mount);
  };
  Pose2D pose = HillClimb(objective, start, o.linear_step, o.angular_step, o.refinements, o.max_iterations);
  if (o.motion_prior && o.wide_gate > 0.0 && Support(cache, pose, points, mount) < o.wide_gate) {
    // Most endpoints are out of the field's reach: climb the wide field, then the field again from
    // its top, and keep whichever top the posterior prefers.
    ++scratch.wide_climbs;
    MatchCache wide(grid_, view, res, scratch.wide_ratios, scratch.wide_fields, min, max, o.wide_reach, o.wide_sigma);
    const auto wide_objective = [&](const Pose2D& p) { return LogFieldScore(wide, p, points, mount) + log_prior(p); };
    const Pose2D wide_top =
        HillClimb(wide_objective, pose, o.wide_linear_step, o.wide_angular_step, o.wide_refinements, o.max_iterations);
    const Pose2D other = HillClimb(objective, wide_top, o.linear_step, o.angular_step, o.refinements, o.max_iterations);
    if (objective(other) > objective(pose)) pose = other;
  }
  if (covariance != nullptr && o.motion_prior) {
    // The scan's curvature by central differences, half a cell and one angular step wide.
    const Eigen::Vector3d h(res / 2.0, res / 2.0, o.angular_step);
    const auto at = [&](const Eigen::Vector3d& d) {
      return LogFieldScore(cache, Pose2D(pose.x + d.x(), pose.y + d.y(), NormalizeAngle(pose.theta + d.z())), points,
                           mount);
    };
    // A saddle or a ridge of the field adds no information: its negative curvature is clipped.
    const Eigen::Matrix3d scan_information = ClippedInformation(at, h);
    *covariance = (o.proposal_sharpness * scan_information + prior.information).inverse();
  }
  return pose;
}

template <typename Grid>
std::size_t BasicDpSlamFilter<Grid>::wide_climbs() const {
  std::size_t total = 0;
  for (const Scratch& s : scratch_) total += s.wide_climbs;
  return total;
}

template <typename Grid>
PriorFloor BasicDpSlamFilter<Grid>::prior_floor() const {
  const ScanMatcherOptions& o = options_.matcher;
  const PriorFloor ceiling{o.prior_floor_linear, o.prior_floor_angular};
  if (!o.prior_floor_adaptive) return ceiling;
  return prior_floor_estimate_.Floor({o.prior_floor_min_linear, o.prior_floor_min_angular}, ceiling);
}

template <typename Grid>
int BasicDpSlamFilter<Grid>::Threads() const {
  return options_.ResolvedThreads();
}

template <typename Grid>
typename BasicDpSlamFilter<Grid>::Scratch& BasicDpSlamFilter<Grid>::ThreadScratch() const {
  return scratch_[static_cast<std::size_t>(omp_get_thread_num()) % scratch_.size()];
}

template <typename Grid>
double BasicDpSlamFilter<Grid>::Weight(const typename Grid::View& view, const Pose2D& base, const LaserScan& scan,
                                       const Pose2D& mount) const {
  const auto lookup = [&](const LatticeCell& c) { return grid_.Find(view, c); };
  return ScanLogLikelihood(observation_, lookup, base, scan, mount, Use(), options_.weight_beam_stride,
                           options_.resolution);
}

template <typename Grid>
CellIncrements BasicDpSlamFilter<Grid>::ScanIncrements(const Pose2D& base, const LaserScan& scan,
                                                       const Pose2D& mount) const {
  // What the scan adds does not depend on the map: trace it into per-cell sums (a cell many beams
  // cross is listed once), which the grid then adds to each particle's view. The sums live in a
  // dense index over the beams' box, at most 512 cells each way from the laser (farther cells, from
  // a long usable range, go to a hash table).
  const ScanUse use = Use();
  const Eigen::Vector2d laser = (base * mount).translation();
  Eigen::Vector2d lo = laser, hi = lo;
  ForEachEvidenceBeam(base, scan, mount, use, [&](const Eigen::Vector2d&, const Eigen::Vector2d& end, bool) {
    lo = lo.cwiseMin(end);
    hi = hi.cwiseMax(end);
  });
  const LatticeCell centre = grid_.WorldToCell(laser);
  constexpr int kHalf = 512;
  const LatticeCell min = grid_.WorldToCell(lo).cwiseMax(centre - LatticeCell(kHalf, kHalf));
  const LatticeCell max = grid_.WorldToCell(hi).cwiseMin(centre + LatticeCell(kHalf, kHalf));
  CellIncrementSums& sums = ThreadScratch().sums;
  sums.Reset(min, max);
  InsertScanEvidence(observation_, [&](const LatticeCell& c, const CellEvidence& d) { sums.Add(c, d); }, base, scan,
                     mount, use, options_.resolution);
  return sums.Build();
}

template <typename Grid>
void BasicDpSlamFilter<Grid>::AddScan(const LaserScan& scan, const Pose2D& odom_pose, const Pose2D& mount) {
  if (!initialized_) {
    // The first scan is the same for every particle: the root observes it, the particles branch off.
    const NodeId root = grid_.AddRoot();
    grid_.Accumulate({grid_.MakeView(root)}, {ScanIncrements(odom_pose, scan, mount)}, Threads());
    auto link = std::make_shared<const PoseLink>(PoseLink{{scan.stamp, odom_pose}, nullptr});
    std::vector<NodeId> nodes;
    for (int i = 0; i < options_.particles; ++i) {
      particles_.push_back({grid_.AddChild(root), odom_pose, 0.0, link});
      nodes.push_back(particles_.back().node);
    }
    nodes = grid_.Prune(nodes);
    for (std::size_t i = 0; i < particles_.size(); ++i) particles_[i].node = nodes[i];
    local_pose_ = local_matcher_.Update(scan, mount, odom_pose).pose;
    last_odom_ = odom_pose;
    last_ess_ = static_cast<double>(particles_.size());
    initialized_ = true;
    ++scans_processed_;
    return;
  }

  // 1. The odometry increment, its translation scaled by the estimate of the odometry's scale,
  //    corrected by matching the scan against the last few scans; the correction goes into the
  //    estimates of the motion prior's floor and of the scale.
  const Pose2D local_previous = local_pose_;
  const Pose2D odometry_step = Between(last_odom_, odom_pose);
  const double scale = odometry_scale();
  const Pose2D predicted = local_previous * Pose2D(scale * odometry_step.x, scale * odometry_step.y, odometry_step.theta);
  const bool estimate_scale = options_.odometry_scale.enabled;
  const LocalMatchResult local = local_matcher_.Update(scan, mount, predicted, estimate_scale);
  local_pose_ = local.pose;
  if (local.accepted) {
    const Pose2D correction = Between(predicted, local_pose_);
    prior_floor_estimate_.Add(correction, odometry_step);
    if (estimate_scale) odometry_scale_.Add(odometry_step, scale, Between(predicted, local.scan_top), local.information);
  }
  const PriorFloor floor = prior_floor();
  // 2. Each particle's sample of that increment; drawn in order so the result is the same for any
  //    thread count. The matcher's prior is the motion model's Gaussian around the increment.
  const Pose2D increment = Between(local_previous, local_pose_);
  const Eigen::Matrix3d step_covariance = motion_.StepCovariance(local_previous, local_pose_);
  const bool sample_posterior =
      options_.matcher.enabled && options_.matcher.motion_prior && options_.matcher.sample_posterior;
  std::vector<MotionPrior> priors;
  std::vector<Eigen::Vector3d> posterior_noise;  // standard normal draws for sample_posterior
  std::normal_distribution<double> standard_normal;
  //    With matcher.climb_from_prediction the climb starts from the prediction itself instead (the
  //    motion model enters through the prior alone, as in GMapping's improved proposal): then
  //    copies resampling drew from one particle, which share their pose and map, share one climb,
  //    covariance and weight, and only their draws around the top differ.
  const bool from_prediction = sample_posterior && options_.matcher.climb_from_prediction;
  for (Particle& p : particles_) {
    priors.push_back(PriorOf(p.pose, increment, step_covariance, floor));
    p.pose = from_prediction ? priors.back().mean : motion_.Sample(p.pose, local_previous, local_pose_, rng_);
    if (sample_posterior) {
      const double u = standard_normal(rng_), v = standard_normal(rng_), w = standard_normal(rng_);
      posterior_noise.emplace_back(u, v, w);
    }
  }
  // 3. Proposal and weight, each particle against its own view of the map (read only here), once
  //    per group of copies.
  const int count = static_cast<int>(particles_.size());
  const int threads = Threads();
  const std::vector<Eigen::Vector2d> points = MatchPoints(scan, Use(), options_.matcher.beam_stride);
  const std::vector<std::size_t> computes = from_prediction ? CopyGroups() : std::vector<std::size_t>();
  std::vector<Pose2D> tops(particles_.size());
  std::vector<Eigen::Matrix3d> covariances(particles_.size());
  std::vector<double> log_likelihoods(particles_.size());
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (int i = 0; i < count; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    if (!computes.empty() && computes[k] != k) continue;
    const Particle& p = particles_[k];
    const typename Grid::View view = grid_.MakeView(p.node);
    tops[k] = p.pose;
    if (options_.matcher.enabled) {
      tops[k] = Match(view, p.pose, points, mount, priors[k], sample_posterior ? &covariances[k] : nullptr);
    }
    // The weight is the scan's likelihood at the top; the particle is then drawn around it.
    log_likelihoods[k] = Weight(view, tops[k], scan, mount) / options_.weight_gain;
  }
  for (std::size_t k = 0; k < particles_.size(); ++k) {
    const std::size_t from = computes.empty() ? k : computes[k];
    if (from != k) ++shared_proposals_;
    Particle& p = particles_[k];
    p.pose = tops[from];
    p.log_weight += log_likelihoods[from];
    if (sample_posterior) {
      const Eigen::Vector3d d = Eigen::LLT<Eigen::Matrix3d>(covariances[from]).matrixL() * posterior_noise[k];
      p.pose = Pose2D(p.pose.x + d.x(), p.pose.y + d.y(), NormalizeAngle(p.pose.theta + d.z()));
    }
  }
  for (Particle& p : particles_) {
    p.trajectory = std::make_shared<const PoseLink>(PoseLink{{scan.stamp, p.pose}, p.trajectory});
  }
  // 4. Resampling when the weights have degenerated.
  std::vector<double> log_weights;
  for (const Particle& p : particles_) log_weights.push_back(p.log_weight);
  const std::vector<double> weights = NormalizeLogWeights(log_weights);
  last_ess_ = EffectiveSampleSize(weights);
  std::vector<std::size_t> parents;
  if (last_ess_ < options_.resample_fraction * static_cast<double>(particles_.size())) {
    parents = SystematicResample(weights, rng_);
    std::vector<Particle> drawn;
    for (std::size_t parent : parents) {
      const Particle& p = particles_[parent];
      drawn.push_back({grid_.AddChild(p.node), p.pose, 0.0, p.trajectory});
    }
    particles_.swap(drawn);
    ++resamplings_;
  } else {
    ShiftLogWeights(particles_);
  }
  best_ = BestAfterStep(weights, parents);
  // 5. The tree is pruned to the particles' ancestries before the scan goes in: a lineage left with
  //    one child is merged with it while the child is still empty, so the scan updates the lineage's
  //    own entries in place instead of adding a copy of each one to the child and merging it back.
  std::vector<NodeId> nodes;
  for (const Particle& p : particles_) nodes.push_back(p.node);
  nodes = grid_.Prune(nodes);
  for (std::size_t i = 0; i < particles_.size(); ++i) particles_[i].node = nodes[i];
  // 6. Each particle's map takes the scan: the increments are traced in parallel, then added to the
  //    particles' maps (in parallel by stripes of cells), once per insertion node.
  const std::vector<Insertion> insertions = Insertions();
  std::vector<CellIncrements> increments(insertions.size());
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (int i = 0; i < static_cast<int>(insertions.size()); ++i) {
    const Insertion& insertion = insertions[static_cast<std::size_t>(i)];
    increments[static_cast<std::size_t>(i)] = ScanIncrements(particles_[insertion.particle].pose, scan, mount);
  }
  std::vector<typename Grid::View> views;
  for (const Insertion& insertion : insertions) views.push_back(grid_.MakeView(insertion.node));
  grid_.Accumulate(views, increments, threads);
  shared_insertions_ += particles_.size() - insertions.size();
  last_odom_ = odom_pose;
  ++scans_processed_;
}

template <typename Grid>
std::vector<typename BasicDpSlamFilter<Grid>::Insertion> BasicDpSlamFilter<Grid>::Insertions() const {
  // Where every child of a node is one copy group (the copies resampling drew from one particle),
  // the scan the children would each take goes into the node: they see it there, as they would in
  // their own entries, and it is traced and stored once by the group's first member.
  std::vector<Insertion> out;  // in particle order
  if constexpr (!Grid::kChildrenSeeWrites) {
    for (std::size_t i = 0; i < particles_.size(); ++i) out.push_back({particles_[i].node, i});
  } else {
    const std::vector<std::size_t> copy_of = CopyGroups();
    std::vector<std::size_t> members(particles_.size(), 0);
    for (std::size_t first : copy_of) ++members[first];
    for (std::size_t i = 0; i < particles_.size(); ++i) {
      const NodeId leaf = particles_[i].node;
      const std::size_t first = copy_of[i];
      // A group is only ever formed below a parent (CopyGroups), so the parent exists here.
      const bool whole_family = members[first] >= 2 && members[first] == grid_.children(grid_.parent(leaf));
      if (!whole_family) {
        out.push_back({leaf, i});
      } else if (first == i) {
        out.push_back({grid_.parent(leaf), i});
      }
    }
  }
  return out;
}

template <typename Grid>
std::vector<std::size_t> BasicDpSlamFilter<Grid>::CopyGroups() const {
  // Particles with one pose whose leaves are empty children of one node see the same map. A grid
  // whose children hold copies cannot tell: there each particle is its own group.
  std::vector<std::size_t> first(particles_.size());
  for (std::size_t i = 0; i < particles_.size(); ++i) first[i] = i;
  if constexpr (Grid::kChildrenSeeWrites) {
    std::unordered_map<NodeId, std::vector<std::size_t>> below;  // parent -> its groups' first members
    for (std::size_t i = 0; i < particles_.size(); ++i) {
      const NodeId parent = grid_.parent(particles_[i].node);
      if (parent == kNoNode || grid_.cell_count(particles_[i].node) != 0) continue;
      std::vector<std::size_t>& groups = below[parent];
      const Pose2D& q = particles_[i].pose;
      for (std::size_t j : groups) {
        const Pose2D& r = particles_[j].pose;
        if (q.x == r.x && q.y == r.y && q.theta == r.theta) {
          first[i] = j;
          break;
        }
      }
      if (first[i] == i) groups.push_back(i);
    }
  }
  return first;
}

template <typename Grid>
Trajectory2D BasicDpSlamFilter<Grid>::BestTrajectory() const {
  Trajectory2D out;
  if (particles_.empty()) return out;
  for (const PoseLink* l = particles_[Best()].trajectory.get(); l != nullptr; l = l->previous.get()) {
    out.push_back(l->pose);
  }
  std::reverse(out.begin(), out.end());
  return out;
}

template <typename Grid>
MapData BasicDpSlamFilter<Grid>::BestMap() const {
  if (particles_.empty()) {
    MapData map;
    map.resolution = options_.resolution;
    return map;
  }
  const typename Grid::View view = grid_.MakeView(particles_[Best()].node);
  return EvidenceToMap([&](const LatticeCell& c) { return grid_.Find(view, c); }, grid_.bounds_min(),
                       grid_.bounds_size(), options_.resolution);
}

template <typename Grid>
Pose2D BasicDpSlamFilter<Grid>::BestPose() const {
  return particles_.empty() ? Pose2D() : particles_[Best()].pose;
}

template <typename Grid>
std::vector<WeightedPose> BasicDpSlamFilter<Grid>::Particles() const {
  std::vector<double> log_weights;
  for (const Particle& p : particles_) log_weights.push_back(p.log_weight);
  const std::vector<double> weights = NormalizeLogWeights(log_weights);
  std::vector<WeightedPose> out;
  for (std::size_t i = 0; i < particles_.size(); ++i) out.push_back({particles_[i].pose, weights[i]});
  return out;
}

}  // namespace sar_slam::core
