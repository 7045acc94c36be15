#include "sar_slam/core/dpslam/dpslam_filter.h"
#include "sar_slam/core/eval/trajectory_error.h"
#include "sar_slam/core/sim/drive.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <sstream>

namespace sar_slam::core {
namespace {

// The first `count` frames of the demo world's office loop driven with `drive`.
std::vector<DriveFrame> OfficeLoopFrames(const DriveOptions& drive, std::size_t count) {
  const DemoScenario demo = OfficeLoopDemo();
  std::vector<DriveFrame> frames = DriveWaypoints(demo.world, demo.start, demo.waypoints, 10.0, drive);
  frames.resize(std::min(count, frames.size()));
  return frames;
}

// The first `count` frames of the demo world's office loop driven with a 3 % odometry scale error
// (drive seed `seed`); *drive receives the drive options (the laser mount).
std::vector<DriveFrame> DriftingOfficeLoop(std::uint64_t seed, std::size_t count, DriveOptions* drive) {
  drive->drift.scale_error = 0.03;
  drive->seed = seed;
  return OfficeLoopFrames(*drive, count);
}

// The first 400 frames (the first two corridors, ~25 m) of the demo office world driven with
// strongly drifting odometry (3 % scale, 2 deg/m heading bias) and `laser`; *drive receives the
// drive options (the laser mount).
std::vector<DriveFrame> StronglyDriftingCorridors(const LaserProfile& laser, DriveOptions* drive) {
  drive->drift.scale_error = 0.03;
  drive->drift.heading_bias_per_metre = 0.035;
  drive->seed = 3;
  drive->laser = laser;
  return OfficeLoopFrames(*drive, 400);
}

// Those corridors seen by a long-range laser (SICK LMS200): the filter must recover the true
// trajectory far better than the odometry does (measured: odometry 0.45 m, DP-SLAM 0.039 m). The
// URG-04LX in the same drive is the next test's.
TEST(DpSlamFilter, CorrectsDriftingOdometryInTheDemoWorld) {
  DriveOptions drive;
  const std::vector<DriveFrame> frames = StronglyDriftingCorridors(LaserProfile::SickLms200(181), &drive);

  DpSlamOptions options;
  options.particles = 8;
  DpSlamFilter filter(options, 42);
  Trajectory2D truth, odometry;
  for (std::size_t i = 0; i < frames.size(); i += 4) {  // 2.5 Hz, as a keyframed log would be
    filter.AddScan(frames[i].scan, frames[i].odom, drive.laser_mount);
    truth.emplace_back(frames[i].stamp, frames[i].truth);
    odometry.emplace_back(frames[i].stamp, frames[i].odom);
  }
  const Trajectory2D estimate = filter.BestTrajectory();
  ASSERT_EQ(estimate.size(), truth.size());
  const double odometry_ate = EvaluateTrajectory(truth, odometry).ate_rmse;
  const double slam_ate = EvaluateTrajectory(truth, estimate).ate_rmse;
  EXPECT_GT(odometry_ate, 0.3);
  EXPECT_LT(slam_ate, odometry_ate / 4.0) << "odometry " << odometry_ate << " m, DP-SLAM " << slam_ate << " m";
  EXPECT_LE(filter.grid().node_count(), 2u * options.particles - 1);
  EXPECT_EQ(filter.grid().CheckInvariants(), "");
  std::cout << "ATE odometry " << odometry_ate << " m, DP-SLAM " << slam_ate << " m, " << filter.resamplings()
            << " resamplings, " << filter.grid().entry_count() << " grid entries\n";
}

// The same corridors seen by the URG-04LX (5.6 m) in the demo's 15 m corridors: for long
// stretches the walls say nothing about the position along the corridor. A climb of the endpoint
// score alone slides along it; the climb of the posterior (motion_prior) keeps the odometry's
// position there and corrects the rest, so it must end well below the odometry's error, and below
// the score-only climb's.
TEST(DpSlamFilter, MotionPriorKeepsTheOdometryWhereTheCorridorSaysNothing) {
  DriveOptions drive;
  const std::vector<DriveFrame> frames = StronglyDriftingCorridors(LaserProfile::HokuyoUrg04lx(), &drive);
  const auto run = [&](bool motion_prior) {
    DpSlamOptions options;
    options.particles = 8;
    options.matcher.motion_prior = motion_prior;
    DpSlamFilter filter(options, 42);
    Trajectory2D truth, odometry;
    for (std::size_t i = 0; i < frames.size(); i += 4) {
      filter.AddScan(frames[i].scan, frames[i].odom, drive.laser_mount);
      truth.emplace_back(frames[i].stamp, frames[i].truth);
      odometry.emplace_back(frames[i].stamp, frames[i].odom);
    }
    return std::make_pair(EvaluateTrajectory(truth, odometry).ate_rmse,
                          EvaluateTrajectory(truth, filter.BestTrajectory()).ate_rmse);
  };
  const auto [odometry_ate, posterior_ate] = run(true);
  const double score_only_ate = run(false).second;
  std::cout << "ATE odometry " << odometry_ate << " m, posterior climb " << posterior_ate << " m, score-only climb "
            << score_only_ate << " m\n";
  EXPECT_LT(posterior_ate, odometry_ate / 2.0);
  EXPECT_LT(posterior_ate, score_only_ate);
}

// The demo bag's drive (the URG-04LX at 10 Hz, the default odometry drift), its first 600 frames
// (the first two corridors and a turn), every frame processed. Each 5 cm step's motion prior gets
// matcher.prior_floor_* added. The fixed 1 cm and 0.18 deg are several times the step's own noise,
// and along the corridor, where the walls say nothing, the particles wander by that much per step.
// The floor estimated from the local matcher's corrections (the default) must fall well below it
// on this clean odometry and bring the error well down. Measured: the fixed floor 0.0384 m, the
// estimated one (1 mm, 0.053 deg) 0.0197 m, 0.51x (under 0.5 with the local matcher's field of 5 cm
// cells before 2026-12-24).
TEST(DpSlamFilter, TheFloorEstimatedFromTheDataSuitsAFastLaser) {
  const DriveOptions drive;
  const std::vector<DriveFrame> frames = OfficeLoopFrames(drive, 600);
  const auto run = [&](bool adaptive, PriorFloor* floor) {
    DpSlamOptions options;
    options.particles = 8;
    options.matcher.prior_floor_adaptive = adaptive;
    DpSlamFilter filter(options, 42);
    Trajectory2D truth;
    for (const DriveFrame& frame : frames) {
      filter.AddScan(frame.scan, frame.odom, drive.laser_mount);
      truth.emplace_back(frame.stamp, frame.truth);
    }
    *floor = filter.prior_floor();
    return EvaluateTrajectory(truth, filter.BestTrajectory()).ate_rmse;
  };
  PriorFloor fixed, estimated;
  const double fixed_ate = run(false, &fixed);
  const double estimated_ate = run(true, &estimated);
  std::cout << "ATE with the fixed floor (" << fixed.linear << " m, " << fixed.angular << " rad) " << fixed_ate
            << " m, with the estimated one (" << estimated.linear << " m, " << estimated.angular << " rad) "
            << estimated_ate << " m\n";
  const ScanMatcherOptions defaults;
  EXPECT_EQ(fixed.linear, defaults.prior_floor_linear);
  EXPECT_LT(estimated.linear, 0.3 * defaults.prior_floor_linear);
  EXPECT_LT(estimated_ate, 0.6 * fixed_ate);
}

// A filter that goes on from another's last scan (the hierarchical variant's next segment) takes
// over what that one learned of the floor: a fresh one holds it at the ceiling for its first
// PriorFloorEstimate::kMinCorrections scans.
TEST(DpSlamFilter, ContinuingTheEstimatesOfAnotherFilterKeepsItsFloor) {
  const DriveOptions drive;
  const std::vector<DriveFrame> frames = OfficeLoopFrames(drive, 120);
  DpSlamOptions options;
  options.particles = 4;
  DpSlamFilter first(options, 3);
  for (std::size_t i = 0; i < 100; ++i) first.AddScan(frames[i].scan, frames[i].odom, drive.laser_mount);
  const PriorFloor learned = first.prior_floor();
  ASSERT_LT(learned.linear, 0.5 * options.matcher.prior_floor_linear) << "the drive's clean odometry lowers it";
  DpSlamFilter fresh(options, 4), continued(options, 4);
  continued.ContinueEstimatesOf(first);
  for (std::size_t i = 99; i < 110; ++i) {  // 11 scans: fewer than kMinCorrections
    const Pose2D odom = Between(frames[99].odom, frames[i].odom);
    fresh.AddScan(frames[i].scan, odom, drive.laser_mount);
    continued.AddScan(frames[i].scan, odom, drive.laser_mount);
  }
  EXPECT_EQ(fresh.prior_floor().linear, options.matcher.prior_floor_linear);
  EXPECT_LT(continued.prior_floor().linear, 0.5 * options.matcher.prior_floor_linear);
  EXPECT_NEAR(continued.prior_floor().linear, learned.linear, 0.5 * learned.linear);
}

// Noisy odometry (2 cm and 0.6 deg a 5 cm step at random) for 100 frames of the demo drive, then
// the robot stands still for 300 scans. The floor estimated while driving must survive the stop:
// the scans of a robot that does not move match with no correction at all, and counted they
// would bring the floor down to its least value for the drive after the stop.
TEST(DpSlamFilter, AStopDoesNotLowerTheEstimatedFloor) {
  DriveOptions drive;
  drive.drift.noise_per_metre = 0.1;
  drive.drift.heading_noise_per_metre = 0.05;
  const std::vector<DriveFrame> frames = OfficeLoopFrames(drive, 100);
  DpSlamOptions options;
  options.particles = 4;
  DpSlamFilter filter(options, 8);
  for (const DriveFrame& frame : frames) filter.AddScan(frame.scan, frame.odom, drive.laser_mount);
  const PriorFloor driving = filter.prior_floor();
  EXPECT_GT(driving.linear, 2.0 * options.matcher.prior_floor_min_linear);
  LaserScan still = frames.back().scan;
  for (int i = 0; i < 300; ++i) {
    still.stamp += 0.1;
    filter.AddScan(still, frames.back().odom, drive.laser_mount);
  }
  EXPECT_EQ(filter.prior_floor().linear, driving.linear);
  EXPECT_EQ(filter.prior_floor().angular, driving.angular);
}

// Exact odometry that jumps `offset` m along both world axes (a wheel slip) at frame 150, with the
// local matcher off: the particle's scan then lands that far beside the walls it mapped, whichever
// way they run. Returns the mean error of the best trajectory's displacement from its pose before
// the jump, against the truth's, over the 75 scans after the jump.
double ErrorAfterAnOdometryJump(double wide_gate, double offset) {
  DriveOptions drive;
  drive.drift = OdometryDrift{0.0, 0.0, 0.0, 0.0, 0.0};
  constexpr std::size_t kJump = 150;
  const std::vector<DriveFrame> frames = OfficeLoopFrames(drive, 2 * kJump);
  DpSlamOptions options;
  options.particles = 1;
  options.local_matcher.enabled = false;
  options.matcher.wide_gate = wide_gate;
  DpSlamFilter filter(options, 5);
  Trajectory2D truth;
  for (std::size_t i = 0; i < frames.size(); i += 2) {
    Pose2D odom = frames[i].odom;
    if (i >= kJump) odom = Pose2D(odom.x + offset, odom.y + offset, odom.theta);
    filter.AddScan(frames[i].scan, odom, drive.laser_mount);
    truth.emplace_back(frames[i].stamp, frames[i].truth);
  }
  const Trajectory2D estimate = filter.BestTrajectory();
  EXPECT_EQ(estimate.size(), kJump);
  const std::size_t before = kJump / 2 - 1;
  double error = 0.0;
  for (std::size_t k = before + 1; k < estimate.size(); ++k) {
    const Pose2D moved = Between(estimate[before].pose, estimate[k].pose);
    const Pose2D truly = Between(truth[before].pose, truth[k].pose);
    error += (moved.translation() - truly.translation()).norm();
  }
  if (wide_gate > 0.0 && offset > 0.0) {
    EXPECT_GT(filter.wide_climbs(), 0u);
  } else if (wide_gate == 0.0) {
    EXPECT_EQ(filter.wide_climbs(), 0u);
  }
  return error / static_cast<double>(estimate.size() - before - 1);
}

// 0.4 m each way (0.57 m) is beyond the reach of the climb on the field: the particle keeps the
// slip. The wide field reaches it: the wide climb (matcher.wide_gate) brings the particle back
// onto its map (measured: 0.014 m without the slip, 0.421 m with it and the plain climb, 0.101 m
// with the wide climb). With the top as the particle (the default) the plain climb recovers 0.2 m
// each way by itself (0.052 m), and 0.35 m each way neither climb does (0.247 m; the gate does not
// open: half of the top's endpoints are within the field's reach); with a draw around it (sample_posterior) the plain climb
// kept 0.25 m each way (0.314 m) and the wide one recovered it (0.123 m).
TEST(DpSlamFilter, WideClimbPullsBackAParticleBesideItsMap) {
  const double no_slip = ErrorAfterAnOdometryJump(0.0, 0.0);
  const double plain = ErrorAfterAnOdometryJump(0.0, 0.4);
  const double wide = ErrorAfterAnOdometryJump(0.5, 0.4);
  std::cout << "mean displacement error after the slip: none " << no_slip << " m, plain climb " << plain
            << " m, wide climb " << wide << " m\n";
  EXPECT_GT(plain, no_slip + 0.2);
  EXPECT_LT(wide, no_slip + 0.1);
}

TEST(DpSlamFilter, SameSeedSameTrajectory) {
  const DriveOptions drive;
  const std::vector<DriveFrame> frames = OfficeLoopFrames(drive, 60);
  DpSlamOptions options;
  options.particles = 4;
  DpSlamFilter a(options, 9), b(options, 9);
  for (std::size_t i = 0; i < frames.size(); i += 3) {
    a.AddScan(frames[i].scan, frames[i].odom, drive.laser_mount);
    b.AddScan(frames[i].scan, frames[i].odom, drive.laser_mount);
  }
  const Trajectory2D ta = a.BestTrajectory(), tb = b.BestTrajectory();
  ASSERT_EQ(ta.size(), tb.size());
  for (std::size_t i = 0; i < ta.size(); ++i) {
    EXPECT_EQ(ta[i].pose.x, tb[i].pose.x);
    EXPECT_EQ(ta[i].pose.theta, tb[i].pose.theta);
  }
}

// After a resampling every weight is equal; the best particle must still be the heaviest one of
// the step (a copy of it), not the first one drawn. Two filters of one seed run in lockstep, one
// never resampling, until the other's first resampling: up to there they are the same filter, so
// at that step both must name the same best pose. Before BestAfterStep the resampled filter named
// a copy of its lowest-index parent drawn, a different particle on most resamplings (a review's
// measurement: 7 of 9, up to 1.8 cm apart).
TEST(DpSlamFilter, TheBestParticleSurvivesAResampling) {
  DriveOptions drive;
  const std::vector<DriveFrame> frames = DriftingOfficeLoop(5, 240, &drive);
  int differing_from_the_first = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    DpSlamOptions options;
    options.particles = 12;
    DpSlamOptions never = options;
    never.resample_fraction = 0.0;
    DpSlamFilter resampled(options, seed), kept(never, seed);
    std::size_t i = 0;
    for (; i < frames.size() && resampled.resamplings() == 0; i += 3) {
      resampled.AddScan(frames[i].scan, frames[i].odom, drive.laser_mount);
      kept.AddScan(frames[i].scan, frames[i].odom, drive.laser_mount);
    }
    ASSERT_EQ(resampled.resamplings(), 1u) << "seed " << seed << ": no resampling in the drive";
    const std::vector<WeightedPose> weighted = kept.Particles();
    const auto heaviest = std::max_element(weighted.begin(), weighted.end(), [](const WeightedPose& a, const WeightedPose& b) {
      return a.weight < b.weight;
    });
    EXPECT_EQ(kept.BestPose().x, heaviest->pose.x) << "seed " << seed;
    const Pose2D best = resampled.BestPose();
    EXPECT_EQ(best.x, kept.BestPose().x) << "seed " << seed << ", scan " << i / 3;
    EXPECT_EQ(best.y, kept.BestPose().y) << "seed " << seed;
    EXPECT_EQ(best.theta, kept.BestPose().theta) << "seed " << seed;
    if (best.x != resampled.Particles().front().pose.x) ++differing_from_the_first;
  }
  // The case the old rule got wrong occurs here: the heaviest is not always the first drawn.
  EXPECT_GT(differing_from_the_first, 0);
}

// The three proposals: the top of the climb (the default), or a draw around it with the climb
// started from a motion sample or from the prediction (copies of one particle then share it).
struct Proposal {
  const char* name;
  bool sample_posterior;
  bool climb_from_prediction;
  bool shares() const { return sample_posterior && climb_from_prediction; }
};
constexpr Proposal kProposals[] = {{"the top", false, false},
                                   {"a draw, climbed from a motion sample", true, false},
                                   {"a draw, climbed from the prediction", true, true}};

void SetProposal(const Proposal& proposal, DpSlamOptions* options) {
  options->matcher.sample_posterior = proposal.sample_posterior;
  options->matcher.climb_from_prediction = proposal.climb_from_prediction;
}

// The particles' steps run on several threads; their number changes nothing, not even the bytes of
// the state file (the grid's cell lists included), whichever proposal the particles take.
TEST(DpSlamFilter, ThreadCountChangesNothing) {
  DriveOptions drive;
  const std::vector<DriveFrame> frames = DriftingOfficeLoop(2, 90, &drive);
  for (const Proposal& proposal : kProposals) {
    SCOPED_TRACE(proposal.name);
    std::string first_state;
    for (const int threads : {1, 2, 3}) {
      DpSlamOptions options;
      options.particles = 8;
      options.resample_fraction = 0.9;
      options.threads = threads;
      SetProposal(proposal, &options);
      DpSlamFilter filter(options, 4);
      for (std::size_t i = 0; i < frames.size(); i += 3) filter.AddScan(frames[i].scan, frames[i].odom, drive.laser_mount);
      EXPECT_GT(filter.resamplings(), 2u);
      EXPECT_EQ(filter.shared_proposals() > 0, proposal.shares());
      std::stringstream state;
      ASSERT_TRUE(filter.SaveState(state).ok());
      if (threads == 1) {
        first_state = state.str();
      } else {
        EXPECT_EQ(state.str(), first_state) << threads << " threads";
      }
    }
  }
}

// save_state then load_state continues to the same result as an uninterrupted run: the state file
// holds everything the next step reads (tree, grid, particles, trajectories, local matcher window,
// random engine). The restored filter is built with another seed on purpose: the seed must come
// from the file.
void LoadedStateContinuesExactly(const Proposal& proposal, bool estimate_odometry_scale = false) {
  DriveOptions drive;
  const std::vector<DriveFrame> frames = DriftingOfficeLoop(5, 120, &drive);
  DpSlamOptions options;
  options.particles = 6;
  options.resample_fraction = 0.9;  // resample often, so the tree branches and merges
  options.odometry_scale.enabled = estimate_odometry_scale;
  SetProposal(proposal, &options);
  DpSlamFilter uninterrupted(options, 11), first_half(options, 11);
  std::stringstream state;
  for (std::size_t i = 0; i < frames.size(); i += 3) {
    uninterrupted.AddScan(frames[i].scan, frames[i].odom, drive.laser_mount);
    if (i < 60) first_half.AddScan(frames[i].scan, frames[i].odom, drive.laser_mount);
    if (i == 57) {
      ASSERT_TRUE(first_half.SaveState(state).ok());
    }
  }
  DpSlamFilter resumed(options, 999);
  const Status loaded = resumed.LoadState(state);
  ASSERT_TRUE(loaded.ok()) << loaded.message();
  EXPECT_EQ(resumed.grid().CheckInvariants(), "");
  EXPECT_EQ(resumed.scans_processed(), first_half.scans_processed());
  for (std::size_t i = 60; i < frames.size(); i += 3) resumed.AddScan(frames[i].scan, frames[i].odom, drive.laser_mount);
  EXPECT_GT(uninterrupted.resamplings(), 2u);
  EXPECT_EQ(uninterrupted.shared_proposals() > 0, proposal.shares());
  const Trajectory2D a = uninterrupted.BestTrajectory(), b = resumed.BestTrajectory();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].stamp, b[i].stamp);
    EXPECT_EQ(a[i].pose.x, b[i].pose.x) << "scan " << i;
    EXPECT_EQ(a[i].pose.y, b[i].pose.y) << "scan " << i;
    EXPECT_EQ(a[i].pose.theta, b[i].pose.theta) << "scan " << i;
  }
  EXPECT_EQ(uninterrupted.grid().entry_count(), resumed.grid().entry_count());
  const MapData ma = uninterrupted.BestMap(), mb = resumed.BestMap();
  EXPECT_EQ(ma.cells, mb.cells);
  EXPECT_EQ(uninterrupted.odometry_scale(), resumed.odometry_scale());
  if (estimate_odometry_scale) {
    EXPECT_NE(resumed.odometry_scale(), 1.0);  // the estimate moved, and the file carried it
  } else {
    EXPECT_EQ(resumed.odometry_scale(), 1.0);
  }
}

TEST(DpSlamFilter, LoadedStateContinuesExactlyAsTheUninterruptedRun) {
  for (const Proposal& proposal : kProposals) {
    SCOPED_TRACE(proposal.name);
    LoadedStateContinuesExactly(proposal);
  }
}

// The odometry scale estimate (odometry_scale.enabled) is part of the state too.
TEST(DpSlamFilter, LoadedStateContinuesExactlyWithTheOdometryScaleEstimated) {
  LoadedStateContinuesExactly(kProposals[0], true);
}

// A state loaded "tomorrow": the base driver has started again, so the odometry begins a new frame
// at the saved run's last pose. ContinueOdometryFrom says where the robot is in that frame; the run
// then goes on as the uninterrupted one (to rounding: the steps are computed in another frame).
// Without it the first step is the whole distance the saved run drove.
TEST(DpSlamFilter, ALoadedStateContinuesInARestartedOdometryFrame) {
  DriveOptions drive;
  const std::vector<DriveFrame> frames = DriftingOfficeLoop(5, 120, &drive);
  DpSlamOptions options;
  options.particles = 6;
  options.resample_fraction = 0.9;
  DpSlamFilter uninterrupted(options, 11), first_half(options, 11);
  std::stringstream state;
  for (std::size_t i = 0; i < frames.size(); i += 3) {
    uninterrupted.AddScan(frames[i].scan, frames[i].odom, drive.laser_mount);
    if (i <= 57) first_half.AddScan(frames[i].scan, frames[i].odom, drive.laser_mount);
  }
  ASSERT_TRUE(first_half.SaveState(state).ok());
  const std::string saved = state.str();
  const Pose2D restart = frames[57].odom.inverse();  // the new frame: identity at the saved scan
  ASSERT_GT(frames[57].odom.translation().norm(), 2.0) << "the saved run must have driven somewhere";

  DpSlamFilter resumed(options, 999), unaware(options, 999);
  std::istringstream in_resumed(saved), in_unaware(saved);
  ASSERT_TRUE(resumed.LoadState(in_resumed).ok());
  ASSERT_TRUE(unaware.LoadState(in_unaware).ok());
  resumed.ContinueOdometryFrom(Pose2D::Identity());
  for (std::size_t i = 60; i < frames.size(); i += 3) {
    resumed.AddScan(frames[i].scan, restart * frames[i].odom, drive.laser_mount);
    unaware.AddScan(frames[i].scan, restart * frames[i].odom, drive.laser_mount);
  }
  const Trajectory2D a = uninterrupted.BestTrajectory(), b = resumed.BestTrajectory(), c = unaware.BestTrajectory();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_NEAR(a[i].pose.x, b[i].pose.x, 1e-6) << "scan " << i;
    EXPECT_NEAR(a[i].pose.y, b[i].pose.y, 1e-6) << "scan " << i;
    EXPECT_NEAR(a[i].pose.theta, b[i].pose.theta, 1e-6) << "scan " << i;
  }
  EXPECT_GT((a.back().pose.translation() - c.back().pose.translation()).norm(), 1.0)
      << "without ContinueOdometryFrom the first step after loading is the saved run's whole drive";
}

TEST(DpSlamFilter, BadStateFilesAreRefusedAndLeaveTheFilterUnchanged) {
  const DriveOptions drive;
  const std::vector<DriveFrame> frames = OfficeLoopFrames(drive, 30);
  DpSlamOptions options;
  options.particles = 3;
  DpSlamFilter source(options, 1);
  for (std::size_t i = 0; i < 30; i += 3) source.AddScan(frames[i].scan, frames[i].odom, drive.laser_mount);
  std::stringstream saved;
  ASSERT_TRUE(source.SaveState(saved).ok());
  const std::string bytes = saved.str();

  DpSlamFilter target(options, 2);
  target.AddScan(frames[0].scan, frames[0].odom, drive.laser_mount);
  const auto expect_refused = [&](const std::string& input, const std::string& problem) {
    std::istringstream in(input);
    const Status s = target.LoadState(in);
    EXPECT_FALSE(s.ok());
    EXPECT_NE(s.message().find(problem), std::string::npos) << s.message();
    EXPECT_EQ(target.scans_processed(), 1u);
    EXPECT_EQ(target.BestTrajectory().size(), 1u);
  };
  expect_refused("", "truncated at format tag");
  expect_refused(std::string(40, 'x'), "implausible format tag count");
  expect_refused(bytes.substr(0, bytes.size() / 2), "truncated");
  expect_refused(bytes.substr(0, bytes.size() - 1), "truncated at best particle");
  std::string best_outside = bytes;
  const std::uint64_t past_the_particles = 3;  // the best particle's index, the state's last field
  std::memcpy(&best_outside[bytes.size() - sizeof past_the_particles], &past_the_particles, sizeof past_the_particles);
  expect_refused(best_outside, "the state's best particle 3 is not one of its 3 particles");
  std::string wrong_tag = bytes;
  wrong_tag[10] = 'X';
  expect_refused(wrong_tag, "not a sar_slam DP-SLAM state file");

  DpSlamOptions more = options;
  more.particles = 4;
  DpSlamFilter other(more, 1);
  std::istringstream in(bytes);
  const Status s = other.LoadState(in);
  EXPECT_EQ(s.message(), "the state has 3 particles, this filter is configured for 4");
}

TEST(DpSlamFilter, RejectsBadOptions) {
  DpSlamOptions options;
  options.particles = 0;
  EXPECT_THROW(DpSlamFilter(options, 1), std::invalid_argument);
}

}  // namespace
}  // namespace sar_slam::core
