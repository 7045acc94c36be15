#include "sar_slam/core/odometry/diff_drive.h"

#include "../support/matchers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace sar_slam::core {
namespace {

using test::IsNearly;

const DiffDriveParams kRobot{0.1, 0.1, 0.5};

TEST(DiffDrive, IncrementFormula) {
  // dL = (2*0.1 + 1*0.1)/2 = 0.15 m, dth = (2*0.1 - 1*0.1)/0.5 = 0.2 rad.
  const DiffDriveStep step = DiffDriveIncrement(1.0, 2.0, kRobot);
  EXPECT_DOUBLE_EQ(step.distance, 0.15);
  EXPECT_DOUBLE_EQ(step.dtheta, 0.2);
  // Unequal radii enter each wheel separately.
  const DiffDriveStep uneven = DiffDriveIncrement(1.0, 1.0, {0.1, 0.12, 0.5});
  EXPECT_DOUBLE_EQ(uneven.distance, 0.11);
  EXPECT_NEAR(uneven.dtheta, 0.04, 1e-15);
}

TEST(DiffDrive, StraightLine) {
  const Pose2D end = IntegrateDiffDrive(Pose2D(1.0, 1.0, M_PI / 2.0), 10.0, 10.0, kRobot);
  EXPECT_TRUE(IsNearly(end, Pose2D(1.0, 2.0, M_PI / 2.0), 1e-12));
}

TEST(DiffDrive, TurnOnTheSpot) {
  // Opposite wheel rotations: no translation, dth = 2 * r * w / l.
  const Pose2D end = IntegrateDiffDrive(Pose2D(), -M_PI / 4.0 * 2.5, M_PI / 4.0 * 2.5, kRobot);
  EXPECT_TRUE(IsNearly(end, Pose2D(0.0, 0.0, M_PI / 4.0 * 2.5 * 2.0 * 0.1 / 0.5), 1e-12));
}

TEST(DiffDrive, QuarterCircleArcClosedForm) {
  // A quarter circle of radius R = 1 m to the left: distance pi/2, dth = pi/2, end at (1, 1).
  const DiffDriveStep step{M_PI / 2.0, M_PI / 2.0};
  EXPECT_TRUE(IsNearly(IntegrateArc(Pose2D(), step), Pose2D(1.0, 1.0, M_PI / 2.0), 1e-12));
  // Many small steps along the same arc land at the same place as one exact step.
  Pose2D p;
  for (int i = 0; i < 1000; ++i) p = IntegrateArc(p, {M_PI / 2000.0, M_PI / 2000.0});
  EXPECT_TRUE(IsNearly(p, Pose2D(1.0, 1.0, M_PI / 2.0), 1e-9));
}

TEST(DiffDrive, ArcApproachesStraightLineContinuously) {
  const Pose2D straight = IntegrateArc(Pose2D(), {1.0, 0.0});
  const Pose2D nearly = IntegrateArc(Pose2D(), {1.0, 2e-9});
  EXPECT_TRUE(IsNearly(straight, nearly, 1e-8));
}

TEST(DiffDrive, ValidateNamesTheField) {
  EXPECT_EQ(kRobot.Validate(), "");
  EXPECT_EQ((DiffDriveParams{0.1, 0.1, 0.0}).Validate(), "axle_length must be positive (got 0)");
  EXPECT_EQ((DiffDriveParams{NAN, 0.1, 0.3}).Validate(), "wheel_radius_left must be positive (got nan)");
}

TEST(MotionModel, ZeroNoiseReproducesOdometry) {
  const OdometryMotionModel model(MotionNoise{0.0, 0.0, 0.0, 0.0});
  std::mt19937_64 rng(1);
  const Pose2D from(1.0, 2.0, 0.3), to(1.5, 2.4, 0.9), start(-3.0, 0.0, 1.0);
  const Pose2D sample = model.Sample(start, from, to, rng);
  EXPECT_TRUE(IsNearly(sample, start * Between(from, to), 1e-12));
}

TEST(MotionModel, BackwardsStepIsNotTwoHalfTurns) {
  const OdometryMotionModel model(MotionNoise{0.1, 0.0, 0.0, 0.0});
  // Straight back 5 cm: with rot-per-rot noise only, a correct decomposition has no rotation at all,
  // so every sample is exact.
  std::mt19937_64 rng(3);
  for (int i = 0; i < 20; ++i) {
    EXPECT_TRUE(IsNearly(model.Sample(Pose2D(), Pose2D(), Pose2D(-0.05, 0.0, 0.0), rng), Pose2D(-0.05, 0.0, 0.0), 1e-12));
  }
}

TEST(MotionModel, SampleSpreadMatchesStepCovariance) {
  const OdometryMotionModel model(MotionNoise{0.1, 0.05, 0.1, 0.02});
  const Pose2D from(0.0, 0.0, 0.0), to(1.0, 0.2, 0.4);
  std::mt19937_64 rng(42);
  const int n = 20000;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d v = model.Sample(Pose2D(), from, to, rng).vector();
    mean += v;
    second += v * v.transpose();
  }
  mean /= n;
  const Eigen::Matrix3d cov = second / n - mean * mean.transpose();
  const Eigen::Matrix3d expected = model.StepCovariance(from, to);
  EXPECT_TRUE(mean.isApprox(to.vector(), 0.01)) << mean.transpose();
  for (int r = 0; r < 3; ++r) {
    // Diagonal within 5 % (first-order covariance vs 20000 samples).
    EXPECT_NEAR(cov(r, r), expected(r, r), 0.05 * expected(r, r)) << "row " << r;
  }
}

TEST(MotionModel, SameSeedSameSamples) {
  const OdometryMotionModel model{MotionNoise{}};
  std::mt19937_64 a(7), b(7);
  for (int i = 0; i < 10; ++i) {
    const Pose2D pa = model.Sample(Pose2D(), Pose2D(), Pose2D(0.3, 0.1, 0.2), a);
    const Pose2D pb = model.Sample(Pose2D(), Pose2D(), Pose2D(0.3, 0.1, 0.2), b);
    EXPECT_EQ(pa.x, pb.x);
    EXPECT_EQ(pa.theta, pb.theta);
  }
}

TEST(MotionModel, RejectsNegativeNoise) {
  EXPECT_THROW(OdometryMotionModel(MotionNoise{-0.1, 0.0, 0.0, 0.0}), std::invalid_argument);
  EXPECT_EQ((MotionNoise{0.0, 0.0, NAN, 0.0}).Validate(), "motion noise 'trans_per_trans' must be finite and >= 0 (got nan)");
}

}  // namespace
}  // namespace sar_slam::core
