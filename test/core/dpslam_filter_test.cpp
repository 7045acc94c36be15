#include "sar_slam/core/dpslam/dpslam_filter.h"
#include "sar_slam/core/eval/trajectory_error.h"
#include "sar_slam/core/sim/drive.h"

#include <gtest/gtest.h>

namespace sar_slam::core {
namespace {

// The demo office world driven with strongly drifting odometry (3 % scale, 2 deg/m heading bias)
// and a long-range laser (SICK LMS200): the filter must recover the true trajectory far better than
// the odometry does (measured: odometry 0.45 m, DP-SLAM 0.017 m). With the URG-04LX's 5.6 m in the
// demo's 15 m corridors the along-corridor direction is unobservable for long stretches and the
// filter currently ends 1.46 m off: an open problem of the DP-SLAM issue, not hidden here.
TEST(DpSlamFilter, CorrectsDriftingOdometryInTheDemoWorld) {
  const DemoScenario demo = OfficeLoopDemo();
  DriveOptions drive;
  drive.drift.scale_error = 0.03;
  drive.drift.heading_bias_per_metre = 0.035;
  drive.seed = 3;
  drive.laser = LaserProfile::SickLms200(181);
  std::vector<DriveFrame> frames = DriveWaypoints(demo.world, demo.start, demo.waypoints, 10.0, drive);
  frames.resize(std::min<std::size_t>(frames.size(), 400));  // the first two corridors, ~25 m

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

TEST(DpSlamFilter, SameSeedSameTrajectory) {
  const DemoScenario demo = OfficeLoopDemo();
  DriveOptions drive;
  std::vector<DriveFrame> frames = DriveWaypoints(demo.world, demo.start, demo.waypoints, 10.0, drive);
  frames.resize(60);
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

TEST(DpSlamFilter, RejectsBadOptions) {
  DpSlamOptions options;
  options.particles = 0;
  EXPECT_THROW(DpSlamFilter(options, 1), std::invalid_argument);
}

}  // namespace
}  // namespace sar_slam::core
