// The readers on the shared real logs (../shared/datasets). The expected counts were taken from the
// files with awk, independently of the readers (e.g. `awk '$1=="FLASER"' intel-noisy-odom.log | wc -l`
// gives 910; the 4 backwards intel stamps are lines 301, 607, 633 and 731 of intel-noisy-odom.log).
#include "sar_slam/core/io/carmen_log.h"
#include "sar_slam/core/io/dpslam_log.h"
#include "sar_slam/core/io/tinyslam_log.h"

#include "../support/datasets.h"
#include "../support/matchers.h"

#include <gtest/gtest.h>

#include <cmath>

namespace sar_slam::core {
namespace {

using test::IsNearly;

struct CarmenExpectation {
  const char* file;
  std::size_t lines;
  std::size_t comments;
  std::size_t scans;
  std::size_t beams;
  std::size_t odom_lines;
  std::size_t zero_stamped_odom;
  std::size_t neff;
  double cap;
  std::size_t cap_count;
  std::size_t backwards_scans;
  Pose2D last_odometry;
  double last_stamp;
};

class CarmenDataset : public ::testing::TestWithParam<CarmenExpectation> {};

TEST_P(CarmenDataset, ReadsEveryScanAndFindsTheCap) {
  const CarmenExpectation& e = GetParam();
  SAR_SLAM_REQUIRE_DATASET(path, std::string("laser2d/radish/") + e.file);
  const CarmenLog log = ReadCarmenLogFile(path);
  const CarmenSummary& summary = log.summary;
  EXPECT_EQ(summary.lines_read, e.lines);
  EXPECT_EQ(summary.comment_lines, e.comments);
  EXPECT_EQ(summary.skipped.total(), 0u) << summary.skipped.issues()[0].message;
  ASSERT_EQ(log.lasers.size(), e.scans);
  EXPECT_EQ(summary.records.at("FLASER"), e.scans);
  std::size_t odd_beam_counts = 0;
  std::size_t backwards = 0;
  double newest = -1.0;
  for (const CarmenLaser& laser : log.lasers) {
    odd_beam_counts += laser.scan.ranges.size() != e.beams;
    if (laser.stamp < newest) ++backwards;
    newest = std::max(newest, laser.stamp);
    ASSERT_TRUE(laser.has_poses);
  }
  EXPECT_EQ(odd_beam_counts, 0u);
  EXPECT_EQ(backwards, e.backwards_scans);
  EXPECT_EQ(log.odometry.size(), e.odom_lines);
  std::size_t zero = 0;
  for (const CarmenOdometry& odometry : log.odometry) zero += odometry.stamp == 0.0;
  EXPECT_EQ(zero, e.zero_stamped_odom);
  const auto neff = summary.unused_types.find("NEFF");
  EXPECT_EQ(neff == summary.unused_types.end() ? 0u : neff->second, e.neff);
  EXPECT_EQ(summary.cap.source, CapSource::kDetected);
  EXPECT_DOUBLE_EQ(summary.cap.value, e.cap);
  EXPECT_EQ(summary.cap.occurrences, e.cap_count);
  EXPECT_EQ(summary.no_return_beams, e.cap_count);
  EXPECT_EQ(log.lasers.back().scan.range_max, static_cast<float>(e.cap));
  EXPECT_TRUE(IsNearly(log.lasers.back().odometry, e.last_odometry, 1e-9));
  EXPECT_DOUBLE_EQ(log.lasers.back().stamp, e.last_stamp);
}

INSTANTIATE_TEST_SUITE_P(
    SharedLogs, CarmenDataset,
    ::testing::Values(
        CarmenExpectation{"intel-noisy-odom.log", 915, 3, 910, 180, 0, 0, 0, 81.83, 4172, 4,
                          Pose2D(24.886139, -9.679383, -1.043426), 2683.77},
        CarmenExpectation{"intel-corrected.log", 16365, 2, 910, 180, 14541, 841, 910, 81.83, 4172, 4,
                          Pose2D(-0.596494, -0.101202, 0.0119294), 2683.77},
        CarmenExpectation{"aces-noisy-odom.log", 447, 3, 440, 180, 0, 0, 0, 50.0, 620, 0,
                          Pose2D(-13.169469, -31.706581, 0.017566), 1339.08},
        CarmenExpectation{"aces-corrected.log", 8700, 2, 440, 180, 7814, 440, 440, 50.0, 620, 0,
                          Pose2D(7.47015, -18.9659, 3.11009), 1339.08},
        CarmenExpectation{"malaga-campus-loop-raw.log", 453, 3, 225, 361, 224, 0, 0, 81.9, 9312, 0,
                          Pose2D(-4.802416, -21.163718, -1.862335), 1137834284.788331}),
    [](const ::testing::TestParamInfo<CarmenExpectation>& info) {
      std::string name = info.param.file;
      name = name.substr(0, name.find('.'));
      for (char& c : name) c = c == '-' ? '_' : c;
      return name;
    });

TEST(CarmenDataset, CorrectedLogsHoldTheSameScansAsTheNoisyOnes) {
  SAR_SLAM_REQUIRE_DATASET(corrected_path, "laser2d/radish/intel-corrected.log");
  SAR_SLAM_REQUIRE_DATASET(noisy_path, "laser2d/radish/intel-noisy-odom.log");
  const CarmenLog corrected = ReadCarmenLogFile(corrected_path);
  const CarmenLog noisy = ReadCarmenLogFile(noisy_path);
  ASSERT_EQ(corrected.lasers.size(), noisy.lasers.size());
  for (std::size_t i = 0; i < noisy.lasers.size(); ++i) {
    ASSERT_EQ(corrected.lasers[i].stamp, noisy.lasers[i].stamp) << i;
    ASSERT_EQ(corrected.lasers[i].scan.ranges, noisy.lasers[i].scan.ranges) << i;
  }
  // The first corrected pose, as in intel-reference.tum.
  EXPECT_TRUE(IsNearly(corrected.lasers[0].odometry, Pose2D(0.600266, -0.0320327, -0.354665), 1e-12));
}

TEST(CarmenDataset, MalagaLaserOffset) {
  SAR_SLAM_REQUIRE_DATASET(path, "laser2d/radish/malaga-campus-loop-raw.log");
  const CarmenLog log = ReadCarmenLogFile(path);
  EXPECT_EQ(log.NumericParam("robot_frontlaser_offset"), std::optional<double>(0.78));
  EXPECT_NEAR(log.lasers[0].scan.AngleMax(), M_PI / 2.0, 1e-6);
  EXPECT_NEAR(log.lasers[0].scan.angle_increment, 0.5 * M_PI / 180.0, 1e-9);
}

TEST(DpSlamDataset, Loop5) {
  SAR_SLAM_REQUIRE_DATASET(path, "laser2d/dpslam/loop5.log");
  const OdometryScanLog log = ReadDpSlamLogFile(path);
  EXPECT_EQ(log.lines_read, 1102u);
  EXPECT_EQ(log.odometry_lines, 551u);
  EXPECT_EQ(log.skipped.total(), 0u);
  ASSERT_EQ(log.scans.size(), 551u);
  EXPECT_EQ(log.scans[0].scan.ranges.size(), 181u);
  EXPECT_EQ(log.cap.source, CapSource::kDetected);
  EXPECT_DOUBLE_EQ(log.cap.value, 8.183);
  EXPECT_EQ(log.cap.occurrences, 6468u);
  EXPECT_EQ(log.no_return_beams, 6468u + 186u + 72u);  // 8.183, 8.187 and 8.191
  EXPECT_TRUE(IsNearly(log.scans[0].odometry, Pose2D(-2.424026, 4.800517, 2.590948), 1e-12));
  EXPECT_TRUE(IsNearly(log.scans.back().odometry, Pose2D(-3.064912, 4.292515, 0.242609), 1e-12));
  EXPECT_DOUBLE_EQ(log.scans.back().stamp, 1.0 + 550.0 / 5.0);
}

// The final odometry was integrated independently (a 15-line Python script over q1/q2 with the same
// model: 2000 ticks/rev, r = 0.077 m, axle 0.33 m, exact arcs).
struct TinySlamExpectation {
  const char* file;
  std::size_t scans;
  double first_stamp;
  double last_stamp;
  std::size_t no_return;
  std::size_t error_codes;
  Pose2D last_odometry;
};

class TinySlamDataset : public ::testing::TestWithParam<TinySlamExpectation> {};

TEST_P(TinySlamDataset, ReadsEveryLine) {
  const TinySlamExpectation& e = GetParam();
  SAR_SLAM_REQUIRE_DATASET(path, std::string("laser2d/tinyslam/") + e.file);
  const OdometryScanLog log = ReadTinySlamLogFile(path);
  EXPECT_EQ(log.skipped.total(), 0u);
  ASSERT_EQ(log.scans.size(), e.scans);
  EXPECT_DOUBLE_EQ(log.scans.front().stamp, e.first_stamp);
  EXPECT_DOUBLE_EQ(log.scans.back().stamp, e.last_stamp);
  for (const OdometryScan& scan : log.scans) {
    ASSERT_EQ(scan.scan.ranges.size(), 682u);
    ASSERT_TRUE(std::isfinite(scan.odometry.x) && std::isfinite(scan.odometry.y));
  }
  EXPECT_EQ(log.no_return_beams, e.no_return);
  EXPECT_EQ(log.invalid_beams, e.error_codes);
  EXPECT_TRUE(IsNearly(log.scans.back().odometry, e.last_odometry, 1e-6));
}

INSTANTIATE_TEST_SUITE_P(SharedLogs, TinySlamDataset,
                         ::testing::Values(TinySlamExpectation{"exp1.dat", 756, 212.387282, 287.007421, 270531, 14391,
                                                               Pose2D(-5.779360423283776, -2.981849784030261,
                                                                      1.866315475742577)},
                                           TinySlamExpectation{"exp3.dat", 525, 589.923412, 641.640773, 189070, 11104,
                                                               Pose2D(-6.6812483781206025, 0.8719713183823276,
                                                                      1.4866016436786942)}),
                         [](const ::testing::TestParamInfo<TinySlamExpectation>& info) {
                           return std::string(info.param.file).substr(0, 4);
                         });

}  // namespace
}  // namespace sar_slam::core
