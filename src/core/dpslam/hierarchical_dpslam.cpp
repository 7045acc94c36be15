#include "sar_slam/core/dpslam/hierarchical_dpslam.h"

#include "sar_slam/core/dpslam/endpoint_field.h"
#include "sar_slam/core/dpslam/resampling.h"

#include <algorithm>
#include <Eigen/Geometry>
#include <omp.h>

#include <cmath>
#include <stdexcept>
#include <unordered_map>

namespace sar_slam::core {

const OptionSchema<DriftNoiseOptions>& DriftNoiseOptions::Schema() {
  using O = DriftNoiseOptions;
  static const OptionSchema<O> schema =
      OptionSchema<O>()
          .Double("trans_per_metre", &O::trans_per_metre, Range::Closed(0.0, 1.0),
                  "m of end-point position noise per metre of segment path")
          .Double("trans_per_rad", &O::trans_per_rad, Range::Closed(0.0, 1.0),
                  "m of end-point position noise per rad of segment rotation")
          .Double("rot_per_metre", &O::rot_per_metre, Range::Closed(0.0, 1.0),
                  "rad of end-point heading noise per metre of segment path")
          .Double("rot_per_rad", &O::rot_per_rad, Range::Closed(0.0, 1.0),
                  "rad of end-point heading noise per rad of segment rotation");
  return schema;
}

const OptionSchema<HierarchicalDpSlamOptions>& HierarchicalDpSlamOptions::Schema() {
  using O = HierarchicalDpSlamOptions;
  static const OptionSchema<O> schema =
      OptionSchema<O>()
          .Bool("enabled", &O::enabled, "run the hierarchical filter for --pipeline dpslam instead of the flat one")
          .Int("segment_scans", &O::segment_scans, Range::Closed(1, 100000), "a segment ends after this many scans")
          .Double("segment_distance", &O::segment_distance, Range::AtLeast(0.0),
                  "... or after this much odometry path, m (0 = scans only)")
          .Int("low_particles", &O::low_particles, Range::Closed(0, 5000),
               "particles of each segment's low-level filter; 0 = dpslam/particles")
          .Int("high_particles", &O::high_particles, Range::Closed(1, 5000), "number of high-level particles")
          .Double("resample_fraction", &O::resample_fraction, Range::Closed(0.0, 1.0),
                  "resample the high level when its effective sample size falls below this fraction")
          .Int("weight_beam_stride", &O::weight_beam_stride, Range::Closed(1, 100),
               "every n-th beam of each segment scan enters the high-level weight")
          .Double("weight_gain", &O::weight_gain, Range::AtLeast(1.0),
                  "the segment's log-likelihood is divided by this before it enters the weights")
          .Bool("match_drift", &O::match_drift,
                "climb each particle's drift sample to the top of the segment's posterior in its map")
          .Int("match_beam_stride", &O::match_beam_stride, Range::Closed(1, 100),
               "every n-th beam of each segment scan enters the drift climb")
          .Bool("carry_estimates", &O::carry_estimates,
                "each segment's low-level filter starts from the last one's prior floor and odometry scale")
          .Nested("drift", &O::drift);
  return schema;
}

std::vector<double> DriftFractions(const std::vector<Pose2D>& segment) {
  const std::size_t n = segment.size();
  std::vector<double> along(n, 0.0), turned(n, 0.0);
  for (std::size_t i = 1; i < n; ++i) {
    along[i] = along[i - 1] + (segment[i].translation() - segment[i - 1].translation()).norm();
    turned[i] = turned[i - 1] + std::abs(AngleDiff(segment[i].theta, segment[i - 1].theta));
  }
  std::vector<double> f(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    if (along[n - 1] > 0.0) {
      f[i] = along[i] / along[n - 1];
    } else if (turned[n - 1] > 0.0) {
      f[i] = turned[i] / turned[n - 1];
    } else if (n > 1) {
      f[i] = static_cast<double>(i) / static_cast<double>(n - 1);
    }
  }
  return f;
}

std::vector<Pose2D> SpreadDrift(const std::vector<Pose2D>& segment, const std::vector<double>& fractions,
                                const Pose2D& delta) {
  std::vector<Pose2D> out;
  out.reserve(segment.size());
  const Eigen::Vector2d origin = segment.empty() ? Eigen::Vector2d::Zero() : segment[0].translation();
  for (std::size_t i = 0; i < segment.size(); ++i) {
    const double f = fractions[i];
    // A heading error accumulated up to pose i swings the path up to it about the segment's start.
    const Eigen::Vector2d p = origin + Eigen::Rotation2Dd(f * delta.theta) * (segment[i].translation() - origin) +
                              f * delta.translation();
    out.emplace_back(p.x(), p.y(), NormalizeAngle(segment[i].theta + f * delta.theta));
  }
  return out;
}

std::vector<Pose2D> SpreadDrift(const std::vector<Pose2D>& segment, const Pose2D& delta) {
  return SpreadDrift(segment, DriftFractions(segment), delta);
}

namespace {

DpSlamOptions Validated(const DpSlamOptions& low, const HierarchicalDpSlamOptions& options) {
  Status status = low.Validate();
  status.Add(options.Validate());
  if (!status.ok()) throw std::invalid_argument("invalid hierarchical DP-SLAM options: " + status.message());
  DpSlamOptions segment = low;
  if (options.low_particles > 0) segment.particles = options.low_particles;
  return segment;
}

std::uint64_t CellKey(const LatticeCell& cell) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(cell.x())) << 32) |
         static_cast<std::uint32_t>(cell.y());
}

}  // namespace

HierarchicalDpSlam::HierarchicalDpSlam(const DpSlamOptions& low, const HierarchicalDpSlamOptions& options,
                                       std::uint64_t seed)
    : low_options_(Validated(low, options)),
      options_(options),
      use_(low.Use()),
      observation_(low.observation),
      rng_(seed),
      grid_(low.resolution),
      scratch_(static_cast<std::size_t>(Threads())) {}

int HierarchicalDpSlam::Threads() const {
  return low_options_.ResolvedThreads();
}

void HierarchicalDpSlam::StartSegment(const LaserScan& scan, const Pose2D& odom_pose, const Pose2D& mount) {
  // Each segment's filter has its own seed, drawn from this filter's engine: deterministic per seed.
  // It goes on with the last segment's estimates of the motion prior's floor and the odometry's
  // scale: a fresh estimate holds the floor at its ceiling for its first PriorFloorEstimate::
  // kMinCorrections scans, most of a segment, and on clean odometry that ceiling is ten times the
  // floor the data give (BENCHMARKS.md, "The low level's estimates carried over").
  auto next = std::make_unique<DpSlamFilter>(low_options_, rng_());
  if (low_ && options_.carry_estimates) next->ContinueEstimatesOf(*low_);
  low_ = std::move(next);
  low_->AddScan(scan, Pose2D::Identity(), mount);
  segment_.clear();
  segment_.push_back({scan, mount});
  segment_odom_start_ = odom_pose;
  segment_odom_path_ = 0.0;
}

void HierarchicalDpSlam::AddScan(const LaserScan& scan, const Pose2D& odom_pose, const Pose2D& mount) {
  ++scans_processed_;
  if (particles_.empty()) {
    // The first scan is the same for every high-level particle: the root observes it at the first
    // odometry pose (the map frame starts there, as the flat filter's does).
    const NodeId root = grid_.AddRoot();
    const AncestryGrid::View view = grid_.MakeView(root);
    InsertScanEvidence(observation_,
                       AddThrough([&](const LatticeCell& c) { return grid_.Find(view, c); },
                                  [&](const LatticeCell& c, const CellEvidence& e) { grid_.Write(root, c, e); }),
                       odom_pose, scan, mount, use_, low_options_.resolution);
    auto link = std::make_shared<const SegmentLink>(SegmentLink{{StampedPose2D(scan.stamp, odom_pose)}, nullptr});
    std::vector<NodeId> nodes;
    for (int i = 0; i < options_.high_particles; ++i) {
      particles_.push_back({grid_.AddChild(root), odom_pose, 0.0, link});
      nodes.push_back(particles_.back().node);
    }
    nodes = grid_.Prune(nodes);
    for (std::size_t i = 0; i < particles_.size(); ++i) particles_[i].node = nodes[i];
    last_ess_ = static_cast<double>(particles_.size());
    StartSegment(scan, odom_pose, mount);
    last_odom_ = odom_pose;
    return;
  }

  segment_odom_path_ += (odom_pose.translation() - last_odom_.translation()).norm();
  last_odom_ = odom_pose;
  low_->AddScan(scan, Between(segment_odom_start_, odom_pose), mount);
  segment_.push_back({scan, mount});
  const bool full = static_cast<int>(segment_.size()) - 1 >= options_.segment_scans;
  const bool far = options_.segment_distance > 0.0 && segment_odom_path_ >= options_.segment_distance;
  if (full || far) {
    CloseSegment();
    StartSegment(scan, odom_pose, mount);
  }
}

Eigen::Vector2d HierarchicalDpSlam::DriftSigma(const std::vector<Pose2D>& segment) const {
  double length = 0.0, rotation = 0.0;
  for (std::size_t i = 1; i < segment.size(); ++i) {
    length += (segment[i].translation() - segment[i - 1].translation()).norm();
    rotation += std::abs(AngleDiff(segment[i].theta, segment[i - 1].theta));
  }
  const DriftNoiseOptions& d = options_.drift;
  return {d.trans_per_metre * length + d.trans_per_rad * rotation, d.rot_per_metre * length + d.rot_per_rad * rotation};
}

Pose2D HierarchicalDpSlam::SampleDrift(const Eigen::Vector2d& sigma) {
  std::normal_distribution<double> unit(0.0, 1.0);
  const double dx = sigma.x() * unit(rng_);
  const double dy = sigma.x() * unit(rng_);
  const double dtheta = sigma.y() * unit(rng_);
  return {dx, dy, dtheta};
}

Pose2D HierarchicalDpSlam::MatchDrift(const Particle& particle, const std::vector<Pose2D>& segment,
                                      const std::vector<double>& fractions, const Eigen::Vector2d& sigma,
                                      const std::vector<std::vector<Eigen::Vector2d>>& points,
                                      const Pose2D& start) const {
  // A drift the prior rules out (a segment that did not move, or zero noise options) stays as drawn.
  if (!(sigma.x() > 0.0) || !(sigma.y() > 0.0)) return start;
  // The windows cover the segment's scan ends at its undrifted poses, and a metre around them.
  const double res = low_options_.resolution;
  CellBox box(particle.pose.translation());
  for (std::size_t i = 1; i < segment.size(); ++i) {
    ForEachMatchPoint(particle.pose * segment[i], points[i], segment_[i].mount,
                      [&](const Eigen::Vector2d& end) { box.Add(end); });
  }
  const LatticeCell min = box.Min(1.0, res), max = box.Max(1.0, res);
  const ScanMatcherOptions& m = low_options_.matcher;
  Scratch& scratch = scratch_[static_cast<std::size_t>(omp_get_thread_num()) % scratch_.size()];
  const AncestryGrid::View view = grid_.MakeView(particle.node);
  EndpointField<AncestryGrid> field(grid_, view, res, scratch.ratios, scratch.fields, min, max, 1, m.endpoint_sigma);
  // Each climbed end stands for match_beam_stride beams, as each weighted beam for
  // weight_beam_stride: the scan part is on the scale of the segment's weight.
  const double scale =
      static_cast<double>(options_.match_beam_stride) / (options_.weight_gain * options_.weight_beam_stride);
  const double info_trans = 1.0 / (sigma.x() * sigma.x()), info_rot = 1.0 / (sigma.y() * sigma.y());
  const auto objective = [&](const Pose2D& delta) {
    const std::vector<Pose2D> drifted = SpreadDrift(segment, fractions, delta);
    double log_field = 0.0;
    for (std::size_t i = 1; i < drifted.size(); ++i) {
      log_field += LogFieldTotal(field, particle.pose * drifted[i], points[i], segment_[i].mount, m.log_field_floor);
    }
    const double log_prior =
        -0.5 * (info_trans * (delta.x * delta.x + delta.y * delta.y) + info_rot * delta.theta * delta.theta);
    return scale * log_field + log_prior;
  };
  return HillClimb(objective, start, m.linear_step, m.angular_step, m.refinements, m.max_iterations);
}

void HierarchicalDpSlam::CloseSegment() {
  const Trajectory2D low = low_->BestTrajectory();
  std::vector<Pose2D> relative;
  for (const StampedPose2D& p : low) relative.push_back(p.pose);

  // Each particle's drift sample of the segment (drawn in order, so that the result does not depend
  // on the thread count), climbed in its own map with match_drift, then scored against that map.
  // The first pose is the shared scan already in every map: it is neither weighted nor inserted.
  const Eigen::Vector2d sigma = DriftSigma(relative);
  std::vector<Pose2D> drifts;
  for (std::size_t k = 0; k < particles_.size(); ++k) drifts.push_back(SampleDrift(sigma));
  const std::vector<double> fractions = DriftFractions(relative);
  // The climb's points of every scan after the shared first one.
  std::vector<std::vector<Eigen::Vector2d>> points(segment_.size());
  if (options_.match_drift) {
    for (std::size_t i = 1; i < segment_.size(); ++i) {
      points[i] = MatchPoints(segment_[i].scan, use_, options_.match_beam_stride);
    }
  }
  std::vector<std::vector<Pose2D>> poses(particles_.size());
  std::vector<double> log_likelihoods(particles_.size());
  const int count = static_cast<int>(particles_.size());
#pragma omp parallel for schedule(dynamic, 1) num_threads(Threads())
  for (int i = 0; i < count; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    const Particle& p = particles_[k];
    const Pose2D drift =
        options_.match_drift ? MatchDrift(p, relative, fractions, sigma, points, drifts[k]) : drifts[k];
    const std::vector<Pose2D> drifted = SpreadDrift(relative, fractions, drift);
    const AncestryGrid::View view = grid_.MakeView(p.node);
    const auto lookup = [&](const LatticeCell& c) { return grid_.Find(view, c); };
    double log_likelihood = 0.0;
    for (std::size_t j = 1; j < drifted.size(); ++j) {
      poses[k].push_back(p.pose * drifted[j]);
      log_likelihood += ScanLogLikelihood(observation_, lookup, poses[k].back(), segment_[j].scan, segment_[j].mount,
                                          use_, options_.weight_beam_stride, low_options_.resolution);
    }
    log_likelihoods[k] = log_likelihood / options_.weight_gain;
  }
  std::vector<double> log_weights;
  for (std::size_t k = 0; k < particles_.size(); ++k) {
    Particle& p = particles_[k];
    p.log_weight += log_likelihoods[k];
    log_weights.push_back(p.log_weight);
  }
  const std::vector<double> weights = NormalizeLogWeights(log_weights);
  last_ess_ = EffectiveSampleSize(weights);
  std::vector<std::size_t> parents;
  if (last_ess_ < options_.resample_fraction * static_cast<double>(particles_.size())) {
    parents = SystematicResample(weights, rng_);
    std::vector<Particle> drawn;
    std::vector<std::vector<Pose2D>> drawn_poses;
    for (std::size_t parent : parents) {
      const Particle& p = particles_[parent];
      drawn.push_back({grid_.AddChild(p.node), p.pose, 0.0, p.chain});
      drawn_poses.push_back(poses[parent]);
    }
    particles_.swap(drawn);
    poses.swap(drawn_poses);
    ++resamplings_;
  } else {
    ShiftLogWeights(particles_);
  }
  best_ = BestAfterStep(weights, parents);

  std::vector<NodeId> nodes;
  for (std::size_t k = 0; k < particles_.size(); ++k) {
    Particle& p = particles_[k];
    const AncestryGrid::View view = grid_.MakeView(p.node);
    const auto lookup = [&](const LatticeCell& c) { return grid_.Find(view, c); };
    const auto write = [&](const LatticeCell& c, const CellEvidence& e) { grid_.Write(p.node, c, e); };
    Trajectory2D stamped;
    for (std::size_t i = 0; i < poses[k].size(); ++i) {
      InsertScanEvidence(observation_, AddThrough(lookup, write), poses[k][i], segment_[i + 1].scan,
                         segment_[i + 1].mount, use_, low_options_.resolution);
      stamped.emplace_back(segment_[i + 1].scan.stamp, poses[k][i]);
    }
    if (!poses[k].empty()) p.pose = poses[k].back();
    p.chain = std::make_shared<const SegmentLink>(SegmentLink{std::move(stamped), p.chain});
    nodes.push_back(p.node);
  }
  nodes = grid_.Prune(nodes);
  for (std::size_t k = 0; k < particles_.size(); ++k) particles_[k].node = nodes[k];
  ++segments_;
}

std::vector<Pose2D> HierarchicalDpSlam::OpenSegmentPoses() const {
  std::vector<Pose2D> out;
  if (!low_) return out;
  const Trajectory2D low = low_->BestTrajectory();
  for (std::size_t i = 1; i < low.size(); ++i) out.push_back(low[i].pose);
  return out;
}

Trajectory2D HierarchicalDpSlam::BestTrajectory() const {
  Trajectory2D out;
  if (particles_.empty()) return out;
  const Particle& best = particles_[Best()];
  std::vector<const SegmentLink*> links;
  for (const SegmentLink* l = best.chain.get(); l != nullptr; l = l->previous.get()) links.push_back(l);
  for (auto it = links.rbegin(); it != links.rend(); ++it) out.insert(out.end(), (*it)->poses.begin(), (*it)->poses.end());
  const std::vector<Pose2D> open = OpenSegmentPoses();
  for (std::size_t i = 0; i < open.size(); ++i) out.emplace_back(segment_[i + 1].scan.stamp, best.pose * open[i]);
  return out;
}

Pose2D HierarchicalDpSlam::BestPose() const {
  if (particles_.empty()) return Pose2D();
  return particles_[Best()].pose * low_->BestPose();
}

std::vector<WeightedPose> HierarchicalDpSlam::Particles() const {
  std::vector<WeightedPose> out;
  if (particles_.empty()) return out;
  std::vector<double> log_weights;
  for (const Particle& p : particles_) log_weights.push_back(p.log_weight);
  const std::vector<double> weights = NormalizeLogWeights(log_weights);
  const Pose2D open = low_->BestPose();
  for (std::size_t i = 0; i < particles_.size(); ++i) out.push_back({particles_[i].pose * open, weights[i]});
  return out;
}

MapData HierarchicalDpSlam::BestMap() const {
  MapData map;
  map.resolution = low_options_.resolution;
  if (particles_.empty()) return map;
  const Particle& best = particles_[Best()];
  const AncestryGrid::View view = grid_.MakeView(best.node);
  // The open segment's scans go into an overlay over the best particle's map, so that the map shows
  // every scan BestTrajectory() has a pose for without touching the high-level grid.
  std::unordered_map<std::uint64_t, CellEvidence> overlay;
  LatticeCell lo = grid_.bounds_min();
  LatticeCell hi = grid_.bounds_min() + grid_.bounds_size();  // exclusive
  bool empty = grid_.bounds_size().x() == 0 || grid_.bounds_size().y() == 0;
  const auto lookup = [&](const LatticeCell& c) -> const CellEvidence* {
    const auto it = overlay.find(CellKey(c));
    return it != overlay.end() ? &it->second : grid_.Find(view, c);
  };
  const auto write = [&](const LatticeCell& c, const CellEvidence& e) {
    overlay[CellKey(c)] = e;
    if (empty) {
      lo = c;
      hi = c + LatticeCell(1, 1);
      empty = false;
    }
    lo = lo.cwiseMin(c);
    hi = hi.cwiseMax(c + LatticeCell(1, 1));
  };
  const std::vector<Pose2D> open = OpenSegmentPoses();
  for (std::size_t i = 0; i < open.size(); ++i) {
    InsertScanEvidence(observation_, AddThrough(lookup, write), best.pose * open[i], segment_[i + 1].scan,
                       segment_[i + 1].mount, use_, low_options_.resolution);
  }
  if (empty) return map;
  return EvidenceToMap(lookup, lo, hi - lo, low_options_.resolution);
}

}  // namespace sar_slam::core
