#include "sar_slam/core/eval/likelihood_bias.h"
#include "sar_slam/core/sim/drive.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>

namespace sar_slam::core {
namespace {

// The first 400 frames of the demo drive (two corridors and a turn, URG-04LX at 10 Hz) with their
// exact poses, in time order or reversed (the robot then backs along the same path, facing forward).
struct Log {
  std::vector<MountedScan> scans;
  std::vector<Pose2D> poses;
};

Log DemoCorridors(bool reversed) {
  const DriveOptions drive;
  const DemoScenario demo = OfficeLoopDemo();
  std::vector<DriveFrame> frames = DriveWaypoints(demo.world, demo.start, demo.waypoints, 10.0, drive);
  frames.resize(std::min<std::size_t>(400, frames.size()));
  if (reversed) std::reverse(frames.begin(), frames.end());
  Log log;
  for (const DriveFrame& frame : frames) {
    log.scans.push_back({frame.scan, drive.laser_mount});
    log.poses.push_back(frame.truth);
  }
  return log;
}

LikelihoodBias Measure(const Log& log, BiasMap map, std::size_t lag = 0) {
  LikelihoodBiasOptions options;
  options.map = map;
  options.lag = lag;
  const Result<LikelihoodBias> bias = MeasureLikelihoodBias(log.scans, log.poses, options);
  EXPECT_TRUE(bias.ok()) << bias.status().message();
  std::cout << FormatLikelihoodBias(options, bias.value()) << "\n";
  return bias.value();
}

// The weight against the map the filter has, made of the scans before, prefers a pose behind the
// true one: toward where the map was seen from. With every other scan in the map, before and after,
// the preference goes; with the 40 scans after (2 m of travel) in it as well, most of it goes.
TEST(LikelihoodBias, TheWeightPrefersThePoseTheMapWasSeenFrom) {
  const Log log = DemoCorridors(false);
  const LikelihoodBias past = Measure(log, BiasMap::kPast);
  const LikelihoodBias both = Measure(log, BiasMap::kLeaveOneOut);
  const LikelihoodBias lag = Measure(log, BiasMap::kLag, 40);
  EXPECT_EQ(past.scans, 399u);
  EXPECT_EQ(both.scans, 400u);
  EXPECT_LT(past.slope_mean + 3.0 * past.slope_se, 0.0);
  EXPECT_LT(past.offset(), -0.001);
  EXPECT_LT(past.curvature_mean, 0.0);
  EXPECT_LT(std::abs(both.slope_mean), 0.25 * std::abs(past.slope_mean));
  EXPECT_LT(std::abs(lag.slope_mean), 0.5 * std::abs(past.slope_mean));
}

// Driven backwards, the scans before a pose were taken ahead of it along its heading, and the
// weight's preference turns to the front: it follows the map's side, not the laser's.
TEST(LikelihoodBias, BackingUpTurnsThePreferenceAround) {
  const LikelihoodBias past = Measure(DemoCorridors(true), BiasMap::kPast);
  EXPECT_GT(past.slope_mean - 3.0 * past.slope_se, 0.0);
  EXPECT_GT(past.offset(), 0.001);
}

TEST(LikelihoodBias, RefusesInputItCannotMeasure) {
  const Log log = DemoCorridors(false);
  LikelihoodBiasOptions options;
  std::vector<Pose2D> short_poses(log.poses.begin(), log.poses.begin() + 10);
  EXPECT_FALSE(MeasureLikelihoodBias(log.scans, short_poses, options).ok());
  EXPECT_FALSE(MeasureLikelihoodBias({log.scans.front()}, {log.poses.front()}, options).ok());
  options.step = 0.0;
  EXPECT_FALSE(MeasureLikelihoodBias(log.scans, log.poses, options).ok());
  options.step = 0.01;
  options.filter.weight_beam_stride = 0;
  EXPECT_FALSE(MeasureLikelihoodBias(log.scans, log.poses, options).ok());
  options.filter.weight_beam_stride = 4;
  options.filter.observation.range_sigma = -1.0;
  const Result<LikelihoodBias> bad = MeasureLikelihoodBias(log.scans, log.poses, options);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("range_sigma"), std::string::npos) << bad.status().message();
}

}  // namespace
}  // namespace sar_slam::core
