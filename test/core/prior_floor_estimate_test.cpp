#include "sar_slam/core/dpslam/prior_floor_estimate.h"

#include <gtest/gtest.h>

#include <random>
#include <sstream>

namespace sar_slam::core {
namespace {

// A 5 cm step straight ahead: the robot moved.
const Pose2D kStep(0.05, 0.0, 0.0);

// `count` seeded Gaussian corrections with standard deviations `sx`, `sy` (m) and `sa` (rad).
void AddGaussian(PriorFloorEstimate& estimate, std::size_t count, double sx, double sy, double sa,
                 std::uint32_t seed) {
  std::mt19937 prng(seed);
  std::normal_distribution<double> unit;
  for (std::size_t i = 0; i < count; ++i) {
    estimate.Add(Pose2D(sx * unit(prng), sy * unit(prng), sa * unit(prng)), kStep);
  }
}

TEST(PriorFloorEstimate, SpreadIsTheStandardDeviationOfGaussianCorrections) {
  PriorFloorEstimate estimate(4000);
  AddGaussian(estimate, 4000, 0.004, 0.002, 0.001, 7);
  const Eigen::Vector3d spread = estimate.Spread();
  EXPECT_NEAR(spread.x(), 0.004, 0.0002);
  EXPECT_NEAR(spread.y(), 0.002, 0.0001);
  EXPECT_NEAR(spread.z(), 0.001, 0.00005);
}

TEST(PriorFloorEstimate, OutliersMoveTheSpreadLittle) {
  // A tenth of the matches failed by up to half a metre (a slip, a match in the wrong corridor):
  // the median of the magnitudes moves by less than a fifth; a standard deviation would grow 20x.
  PriorFloorEstimate estimate(1000);
  std::mt19937 prng(3);
  std::normal_distribution<double> unit;
  std::uniform_real_distribution<double> wild(-0.5, 0.5);
  for (int i = 0; i < 1000; ++i) {
    if (i % 10 == 0) {
      estimate.Add(Pose2D(wild(prng), wild(prng), wild(prng)), kStep);
    } else {
      estimate.Add(Pose2D(0.003 * unit(prng), 0.003 * unit(prng), 0.002 * unit(prng)), kStep);
    }
  }
  const Eigen::Vector3d spread = estimate.Spread();
  EXPECT_GT(spread.x(), 0.003);
  EXPECT_LT(spread.x(), 0.0036);
  EXPECT_LT(spread.z(), 0.0024);
}

TEST(PriorFloorEstimate, FloorIsTheCeilingUntilEnoughCorrectionsThenTheClampedSpread) {
  const PriorFloor lowest{0.001, 0.0003}, highest{0.01, 0.003};
  PriorFloorEstimate estimate(500);
  AddGaussian(estimate, PriorFloorEstimate::kMinCorrections - 1, 0.004, 0.002, 0.001, 11);
  EXPECT_EQ(estimate.Floor(lowest, highest).linear, highest.linear);
  EXPECT_EQ(estimate.Floor(lowest, highest).angular, highest.angular);

  AddGaussian(estimate, 500, 0.004, 0.002, 0.001, 12);
  const PriorFloor floor = estimate.Floor(lowest, highest);
  EXPECT_EQ(floor.linear, estimate.Spread().x());  // the larger of the x and y spreads
  EXPECT_EQ(floor.angular, estimate.Spread().z());

  PriorFloorEstimate exact(100);
  for (int i = 0; i < 100; ++i) exact.Add(Pose2D(), kStep);  // a matcher that never moved the odometry
  EXPECT_EQ(exact.Floor(lowest, highest).linear, lowest.linear);
  EXPECT_EQ(exact.Floor(lowest, highest).angular, lowest.angular);

  PriorFloorEstimate rough(100);
  AddGaussian(rough, 100, 0.05, 0.05, 0.05, 13);
  EXPECT_EQ(rough.Floor(lowest, highest).linear, highest.linear);
  EXPECT_EQ(rough.Floor(lowest, highest).angular, highest.angular);
}

TEST(PriorFloorEstimate, StepsWithoutMotionDoNotCount) {
  // A drive, then a long stop (the matcher's corrections there are nothing): the stop must not
  // fill the window with zeros. A turn on the spot moves, and counts.
  PriorFloorEstimate estimate(200);
  AddGaussian(estimate, 200, 0.004, 0.004, 0.002, 51);
  const Eigen::Vector3d driving = estimate.Spread();
  for (int i = 0; i < 1000; ++i) EXPECT_FALSE(estimate.Add(Pose2D(), Pose2D(0.0002, 0.0, 0.0005)));
  EXPECT_EQ(estimate.Spread(), driving);
  EXPECT_TRUE(estimate.Add(Pose2D(), Pose2D(0.0, 0.0, -0.02)));
  EXPECT_TRUE(estimate.Add(Pose2D(), Pose2D(0.0, 0.0015, 0.0)));
  EXPECT_EQ(estimate.size(), 200u);
}

TEST(PriorFloorEstimate, ForgetsCorrectionsOlderThanItsWindow) {
  // Rubble for 300 steps, then a smooth floor for 200: the estimate is the smooth floor's.
  PriorFloorEstimate estimate(200);
  AddGaussian(estimate, 300, 0.02, 0.02, 0.01, 21);
  AddGaussian(estimate, 200, 0.002, 0.002, 0.001, 22);
  EXPECT_EQ(estimate.size(), 200u);
  EXPECT_LT(estimate.Spread().x(), 0.003);
  EXPECT_LT(estimate.Spread().z(), 0.0015);
}

TEST(PriorFloorEstimate, SavedAndLoadedGivesTheSameFloor) {
  PriorFloorEstimate estimate(300);
  AddGaussian(estimate, 250, 0.004, 0.003, 0.002, 31);
  std::stringstream file;
  BinaryWriter out(file);
  estimate.Save(out);
  ASSERT_TRUE(out.ok());

  PriorFloorEstimate loaded(300);
  BinaryReader in(file);
  ASSERT_TRUE(loaded.Load(in).ok());
  EXPECT_EQ(loaded.size(), estimate.size());
  EXPECT_EQ(loaded.Spread(), estimate.Spread());
  // Both go on alike.
  AddGaussian(estimate, 100, 0.001, 0.001, 0.001, 32);
  AddGaussian(loaded, 100, 0.001, 0.001, 0.001, 32);
  EXPECT_EQ(loaded.Spread(), estimate.Spread());
}

TEST(PriorFloorEstimate, TruncatedInputIsAnErrorAndChangesNothing) {
  PriorFloorEstimate estimate(100);
  AddGaussian(estimate, 50, 0.004, 0.003, 0.002, 41);
  std::stringstream file;
  BinaryWriter out(file);
  estimate.Save(out);
  const std::string bytes = file.str();
  std::stringstream truncated(bytes.substr(0, bytes.size() - 5));

  PriorFloorEstimate target(100);
  AddGaussian(target, 30, 0.01, 0.01, 0.01, 42);
  const Eigen::Vector3d before = target.Spread();
  BinaryReader in(truncated);
  const Status status = target.Load(in);
  EXPECT_FALSE(status.ok());
  EXPECT_NE(status.message().find("truncated"), std::string::npos) << status.message();
  EXPECT_EQ(target.size(), 30u);
  EXPECT_EQ(target.Spread(), before);
}

}  // namespace
}  // namespace sar_slam::core
