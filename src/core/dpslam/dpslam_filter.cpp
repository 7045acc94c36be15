#include "sar_slam/core/dpslam/dpslam_filter.h"

#include "sar_slam/core/dpslam/dpslam_filter_impl.h"

#include <omp.h>

#include <algorithm>
#include <sstream>
#include <unordered_map>

namespace sar_slam::core {

const OptionSchema<ScanMatcherOptions>& ScanMatcherOptions::Schema() {
  using O = ScanMatcherOptions;
  static const OptionSchema<O> schema =
      OptionSchema<O>()
          .Bool("enabled", &O::enabled, "refine each particle's odometry sample by scan matching")
          .Double("linear_step", &O::linear_step, Range::OpenClosed(0.0, 1.0), "first translation step, m")
          .Double("angular_step", &O::angular_step, Range::OpenClosed(0.0, 0.5), "first rotation step, rad")
          .Int("refinements", &O::refinements, Range::Closed(0, 10), "times the steps are halved")
          .Int("max_iterations", &O::max_iterations, Range::Closed(1, 1000), "bound on hill-climbing moves")
          .Double("endpoint_sigma", &O::endpoint_sigma, Range::OpenClosed(0.0, 1.0),
                  "spread of the endpoint score around an obstacle cell's centre, m")
          .Int("beam_stride", &O::beam_stride, Range::Closed(1, 100), "use every n-th beam when matching")
          .Bool("motion_prior", &O::motion_prior,
                "climb the endpoints' log field plus the motion model's log prior, not the endpoint score")
          .Double("log_field_floor", &O::log_field_floor, Range::Closed(-50.0, -0.01),
                  "log field of an endpoint far from every obstacle (motion_prior)")
          .Bool("sample_posterior", &O::sample_posterior,
                "draw each particle from the Gaussian around the top of its posterior (motion_prior)")
          .Bool("climb_from_prediction", &O::climb_from_prediction,
                "start the climb from the prediction, not a motion sample; copies climb once (sample_posterior)")
          .Double("proposal_sharpness", &O::proposal_sharpness, Range::Closed(1.0, 1000.0),
                  "factor on the scan's curvature in that Gaussian's covariance (sample_posterior)")
          .Double("wide_gate", &O::wide_gate, Range::Closed(0.0, 1.0),
                  "climb a wide field too where fewer than this share of the endpoints reach the field (motion_prior); 0 = never")
          .Double("wide_sigma", &O::wide_sigma, Range::OpenClosed(0.0, 1.0), "spread of the wide field, m")
          .Int("wide_reach", &O::wide_reach, Range::Closed(1, O::kMaxWideReach), "cells each way the wide field looks for an obstacle")
          .Double("wide_linear_step", &O::wide_linear_step, Range::OpenClosed(0.0, 1.0),
                  "first translation step of the wide climb, m")
          .Double("wide_angular_step", &O::wide_angular_step, Range::OpenClosed(0.0, 0.5),
                  "first rotation step of the wide climb, rad")
          .Int("wide_refinements", &O::wide_refinements, Range::Closed(0, 10), "times the wide climb's steps are halved")
          .Double("prior_floor_linear", &O::prior_floor_linear, Range::OpenClosed(0.0, 1.0),
                  "standard deviation added to every step's motion prior in x and y, m (the ceiling with prior_floor_adaptive)")
          .Double("prior_floor_angular", &O::prior_floor_angular, Range::OpenClosed(0.0, 1.0),
                  "standard deviation added to every step's motion prior in heading, rad (the ceiling with prior_floor_adaptive)")
          .Bool("prior_floor_adaptive", &O::prior_floor_adaptive,
                "estimate the floor from the local matcher's corrections, at most prior_floor_*")
          .Int("prior_floor_window", &O::prior_floor_window, Range::Closed(1, 100000),
               "corrections the floor's estimate is taken over (prior_floor_adaptive)")
          .Double("prior_floor_min_linear", &O::prior_floor_min_linear, Range::OpenClosed(0.0, 1.0),
                  "least linear floor the estimate gives, m (prior_floor_adaptive)")
          .Double("prior_floor_min_angular", &O::prior_floor_min_angular, Range::OpenClosed(0.0, 1.0),
                  "least angular floor the estimate gives, rad (prior_floor_adaptive)")
          .Rule("prior_floor_min_* at most prior_floor_*",
                {"prior_floor_min_linear", "prior_floor_linear", "prior_floor_min_angular", "prior_floor_angular"},
                [](const O& o) {
                  return o.prior_floor_min_linear <= o.prior_floor_linear &&
                         o.prior_floor_min_angular <= o.prior_floor_angular;
                });
  return schema;
}

int DpSlamOptions::ResolvedThreads() const { return threads > 0 ? threads : omp_get_num_procs(); }

const OptionSchema<DpSlamOptions>& DpSlamOptions::Schema() {
  using O = DpSlamOptions;
  static const OptionSchema<O> schema =
      OptionSchema<O>()
          // At most 5000: beyond a few thousand the ancestry tree's pruning and the insertions'
          // views cost the square of the count (a review measured a prune of 16 000 one-child
          // merges at 0.87 s); the scan-matched proposal needs tens.
          .Int("particles", &O::particles, Range::Closed(1, 5000), "number of particles")
          .Double("resolution", &O::resolution, Range::OpenClosed(0.0, 1.0), "grid cell size, m")
          .Double("resample_fraction", &O::resample_fraction, Range::Closed(0.0, 1.0),
                  "resample when the effective sample size falls below this fraction of the particles")
          .Double("max_usable_range", &O::max_usable_range, Range::AtLeast(0.0),
                  "longer beams only clear free space up to this distance, m; 0 = range_max")
          .Double("no_return_clear_distance", &O::no_return_clear_distance, Range::AtLeast(0.0),
                  "free space along a no-return beam is cleared up to this distance, m")
          .Int("weight_beam_stride", &O::weight_beam_stride, Range::Closed(1, 100),
               "every n-th beam enters the particle weight")
          .Nested("motion", &O::motion)
          .Nested("observation", &O::observation)
          .Double("weight_gain", &O::weight_gain, Range::AtLeast(1.0),
                  "a scan's log-likelihood is divided by this (beams are not independent)")
          .Int("threads", &O::threads, Range::Closed(0, 256), "threads for the particles' proposals; 0 = one per core")
          .Nested("matcher", &O::matcher)
          .Nested("local_matcher", &O::local_matcher)
          .Nested("odometry_scale", &O::odometry_scale);
  return schema;
}

// ---- state files (defined here, so only the AncestryGrid filter has them) ---------------------

namespace {

// The first bytes of a state file; the version changes whenever the layout does.
constexpr char kStateTag[] = "sar_slam dpslam state v4";

void PutPose(BinaryWriter& out, const Pose2D& p) {
  out.Put(p.x);
  out.Put(p.y);
  out.Put(p.theta);
}

Pose2D GetPose(BinaryReader& in, const char* what) {
  Pose2D p;
  p.x = in.Get<double>(what);
  p.y = in.Get<double>(what);
  p.theta = in.Get<double>(what);
  return p;
}

}  // namespace

template <typename Grid>
Status BasicDpSlamFilter<Grid>::SaveState(std::ostream& stream) const {
  BinaryWriter out(stream);
  out.PutString(kStateTag);
  out.Put<std::int32_t>(options_.particles);
  out.Put(options_.resolution);
  std::ostringstream rng;
  rng << rng_;
  out.PutString(rng.str());
  out.Put<std::uint8_t>(initialized_ ? 1 : 0);
  PutPose(out, last_odom_);
  PutPose(out, local_pose_);
  out.Put<std::uint64_t>(resamplings_);
  out.Put<std::uint64_t>(scans_processed_);
  out.Put(last_ess_);
  local_matcher_.Save(out);
  prior_floor_estimate_.Save(out);
  odometry_scale_.Save(out);
  grid_.Save(out);
  // The trajectories are lists that share their tails: write every link once, oldest first, each
  // naming its predecessor by index. A particle's walk stops at the first link an earlier particle
  // already numbered (one list never meets itself), and numbers its new links oldest first.
  std::vector<const PoseLink*> links;
  std::unordered_map<const PoseLink*, std::uint64_t> index;
  for (const Particle& p : particles_) {
    std::vector<const PoseLink*> fresh;
    for (const PoseLink* l = p.trajectory.get(); l != nullptr && index.count(l) == 0; l = l->previous.get()) {
      fresh.push_back(l);
    }
    for (auto it = fresh.rbegin(); it != fresh.rend(); ++it) {
      index[*it] = links.size();
      links.push_back(*it);
    }
  }
  out.Put<std::uint64_t>(links.size());
  for (const PoseLink* l : links) {
    out.Put(l->pose.stamp);
    PutPose(out, l->pose.pose);
    out.Put<std::int64_t>(l->previous ? static_cast<std::int64_t>(index.at(l->previous.get())) : -1);
  }
  out.Put<std::uint64_t>(particles_.size());
  for (const Particle& p : particles_) {
    out.Put(p.node);
    PutPose(out, p.pose);
    out.Put(p.log_weight);
    out.Put<std::int64_t>(p.trajectory ? static_cast<std::int64_t>(index.at(p.trajectory.get())) : -1);
  }
  out.Put<std::uint64_t>(best_);
  if (!out.ok()) return Status::Error("could not write the DP-SLAM state (disk full or stream closed)");
  return Status::Ok();
}

template <typename Grid>
Status BasicDpSlamFilter<Grid>::LoadState(std::istream& stream) {
  BinaryReader in(stream);
  if (in.GetString("format tag", 64) != kStateTag) {
    return in.failed() ? in.status() : Status::Error("not a sar_slam DP-SLAM state file (or another version of one)");
  }
  const auto particles = in.Get<std::int32_t>("particle count");
  const auto resolution = in.Get<double>("resolution");
  if (in.failed()) return in.status();
  if (particles != options_.particles) {
    return Status::Error("the state has " + std::to_string(particles) + " particles, this filter is configured for " +
                         std::to_string(options_.particles));
  }
  if (resolution != options_.resolution) {
    return Status::Error("the state's grid resolution " + std::to_string(resolution) + " m differs from this filter's " +
                         std::to_string(options_.resolution) + " m");
  }
  std::istringstream rng_text(in.GetString("random engine", 1 << 16));
  std::mt19937_64 rng;
  rng_text >> rng;
  if (!in.failed() && !rng_text) in.Fail("unreadable random engine state");
  const bool initialized = in.Get<std::uint8_t>("flags") != 0;
  const Pose2D last_odom = GetPose(in, "last odometry");
  const Pose2D local_pose = GetPose(in, "local matcher pose");
  const auto resamplings = in.Get<std::uint64_t>("resamplings");
  const auto scans = in.Get<std::uint64_t>("scans processed");
  const auto ess = in.Get<double>("effective sample size");
  LocalScanMatcher local_matcher(options_.local_matcher, Threads());
  if (in.failed()) return in.status();
  if (Status s = local_matcher.Load(in); !s.ok()) return s;
  PriorFloorEstimate prior_floor_estimate(static_cast<std::size_t>(options_.matcher.prior_floor_window));
  if (Status s = prior_floor_estimate.Load(in); !s.ok()) return s;
  OdometryScaleEstimate odometry_scale(options_.odometry_scale);
  if (Status s = odometry_scale.Load(in); !s.ok()) return s;
  Result<Grid> grid = Grid::Load(in);
  if (!grid.ok()) return grid.status();
  std::vector<std::shared_ptr<const PoseLink>> links(in.GetCount("trajectory links", std::uint64_t{1} << 32));
  for (std::size_t i = 0; i < links.size() && !in.failed(); ++i) {
    PoseLink l;
    l.pose.stamp = in.Get<double>("trajectory stamp");
    l.pose.pose = GetPose(in, "trajectory pose");
    const auto previous = in.Get<std::int64_t>("trajectory link");
    if (previous >= static_cast<std::int64_t>(i)) return Status::Error("a trajectory link points forward");
    if (previous >= 0) l.previous = links[static_cast<std::size_t>(previous)];
    links[i] = std::make_shared<const PoseLink>(std::move(l));
  }
  std::vector<Particle> loaded(in.GetCount("particles", 1u << 24));
  for (Particle& p : loaded) {
    p.node = in.Get<NodeId>("particle node");
    p.pose = GetPose(in, "particle pose");
    p.log_weight = in.Get<double>("particle weight");
    const auto trajectory = in.Get<std::int64_t>("particle trajectory");
    if (in.failed()) return in.status();
    if (trajectory >= static_cast<std::int64_t>(links.size())) return Status::Error("a particle's trajectory is missing");
    if (trajectory >= 0) p.trajectory = links[static_cast<std::size_t>(trajectory)];
    if (!grid.value().IsNode(p.node) || grid.value().children(p.node) != 0) {
      return Status::Error("a particle's node is not a leaf of the ancestry tree");
    }
  }
  std::vector<NodeId> nodes;
  for (const Particle& p : loaded) nodes.push_back(p.node);
  std::sort(nodes.begin(), nodes.end());
  if (std::adjacent_find(nodes.begin(), nodes.end()) != nodes.end()) {
    return Status::Error("two particles of the state share one node of the ancestry tree");
  }
  const auto best = in.Get<std::uint64_t>("best particle");
  if (in.failed()) return in.status();
  if (initialized && static_cast<int>(loaded.size()) != options_.particles) {
    return Status::Error("the state lists " + std::to_string(loaded.size()) + " particles");
  }
  if (best >= std::max<std::size_t>(loaded.size(), 1)) {
    return Status::Error("the state's best particle " + std::to_string(best) + " is not one of its " +
                         std::to_string(loaded.size()) + " particles");
  }
  rng_ = rng;
  initialized_ = initialized;
  last_odom_ = last_odom;
  local_pose_ = local_pose;
  resamplings_ = resamplings;
  shared_insertions_ = 0;  // statistics of this run, not of the state
  shared_proposals_ = 0;
  for (Scratch& s : scratch_) s.wide_climbs = 0;
  scans_processed_ = scans;
  last_ess_ = ess;
  local_matcher_ = std::move(local_matcher);
  prior_floor_estimate_ = std::move(prior_floor_estimate);
  odometry_scale_ = std::move(odometry_scale);
  grid_ = std::move(grid).value();
  particles_ = std::move(loaded);
  best_ = static_cast<std::size_t>(best);
  return Status::Ok();
}

template <typename Grid>
void BasicDpSlamFilter<Grid>::ContinueOdometryFrom(const Pose2D& odom_pose) {
  if (initialized_) last_odom_ = odom_pose;
}

template <typename Grid>
void BasicDpSlamFilter<Grid>::ContinueEstimatesOf(const BasicDpSlamFilter& previous) {
  prior_floor_estimate_ = previous.prior_floor_estimate_;
  odometry_scale_ = previous.odometry_scale_;
}

template class BasicDpSlamFilter<AncestryGrid>;

}  // namespace sar_slam::core
