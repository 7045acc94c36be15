#include "sar_slam/core/geometry/pose2d.h"

#include "../support/matchers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace sar_slam::core {
namespace {

using test::IsNearly;

TEST(NormalizeAngle, WrapsIntoHalfOpenInterval) {
  EXPECT_DOUBLE_EQ(NormalizeAngle(0.0), 0.0);
  EXPECT_DOUBLE_EQ(NormalizeAngle(M_PI), M_PI);
  EXPECT_DOUBLE_EQ(NormalizeAngle(-M_PI), M_PI);  // -pi is excluded: (-pi, pi]
  EXPECT_NEAR(std::abs(NormalizeAngle(3.0 * M_PI)), M_PI, 1e-12);
  EXPECT_NEAR(NormalizeAngle(2.0 * M_PI + 0.25), 0.25, 1e-15);
  EXPECT_NEAR(NormalizeAngle(-2.0 * M_PI - 0.25), -0.25, 1e-15);
  EXPECT_NEAR(NormalizeAngle(M_PI + 1e-9), -M_PI + 1e-9, 1e-15);
}

TEST(AngleDiff, TakesTheShortWayAcrossPi) {
  EXPECT_NEAR(AngleDiff(M_PI - 0.1, -M_PI + 0.1), -0.2, 1e-12);
  EXPECT_NEAR(AngleDiff(-M_PI + 0.1, M_PI - 0.1), 0.2, 1e-12);
}

TEST(Pose2D, ComposeKnownValues) {
  const Pose2D a(1.0, 2.0, M_PI / 2.0);
  const Pose2D b(3.0, 0.5, M_PI / 4.0);
  // Rotating (3, 0.5) by 90 deg gives (-0.5, 3).
  EXPECT_TRUE(IsNearly(a * b, Pose2D(0.5, 5.0, 3.0 * M_PI / 4.0), 1e-12));
  const Eigen::Vector2d p = a * Eigen::Vector2d(1.0, 0.0);
  EXPECT_NEAR(p.x(), 1.0, 1e-12);
  EXPECT_NEAR(p.y(), 3.0, 1e-12);
}

TEST(Pose2D, InverseAndBetween) {
  std::mt19937 prng(42);
  std::uniform_real_distribution<double> coord(-10.0, 10.0), angle(-M_PI, M_PI);
  for (int i = 0; i < 50; ++i) {
    const Pose2D a(coord(prng), coord(prng), angle(prng));
    const Pose2D b(coord(prng), coord(prng), angle(prng));
    EXPECT_TRUE(IsNearly(a * a.inverse(), Pose2D::Identity(), 1e-12));
    EXPECT_TRUE(IsNearly(a.inverse() * a, Pose2D::Identity(), 1e-12));
    EXPECT_TRUE(IsNearly(a * Between(a, b), b, 1e-12));
  }
}

TEST(Pose2D, InterpolateEndsAndShortestArc) {
  const Pose2D a(0.0, 0.0, M_PI - 0.1), b(2.0, -4.0, -M_PI + 0.1);
  EXPECT_TRUE(IsNearly(Interpolate(a, b, 0.0), a, 1e-15));
  EXPECT_TRUE(IsNearly(Interpolate(a, b, 1.0), b, 1e-12));
  // Halfway across the +-pi seam is pi, not 0.
  EXPECT_TRUE(IsNearly(Interpolate(a, b, 0.5), Pose2D(1.0, -2.0, M_PI), 1e-12));
}

TEST(Pose2D, ComposeJacobiansMatchFiniteDifferences) {
  const Pose2D a(0.3, -1.2, 0.7), b(2.0, 0.4, -0.3);
  Eigen::Matrix3d j_a, j_b;
  ComposeJacobians(a, b, &j_a, &j_b);
  const double h = 1e-7;
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d da = a.vector(), db = b.vector();
    da[k] += h;
    db[k] += h;
    const Eigen::Vector3d c = (a * b).vector();
    Eigen::Vector3d dca = (Pose2D(da[0], da[1], da[2]) * b).vector() - c;
    Eigen::Vector3d dcb = (a * Pose2D(db[0], db[1], db[2])).vector() - c;
    for (int r = 0; r < 3; ++r) {
      EXPECT_NEAR(dca[r] / h, j_a(r, k), 1e-6) << "d c" << r << " / d a" << k;
      EXPECT_NEAR(dcb[r] / h, j_b(r, k), 1e-6) << "d c" << r << " / d b" << k;
    }
  }
}

TEST(Pose2D, CovarianceOfCompositionWithPureHeadingUncertainty) {
  // Heading variance s^2 on a, then 1 m straight ahead: the end point's lateral variance is s^2 * 1.
  PoseWithCovariance a, b;
  a.covariance(2, 2) = 0.01;
  b.pose = Pose2D(1.0, 0.0, 0.0);
  const PoseWithCovariance c = ComposeWithCovariance(a, b);
  Eigen::Matrix3d expected;
  expected << 0.0, 0.0, 0.0,  //
      0.0, 0.01, 0.01,        //
      0.0, 0.01, 0.01;
  EXPECT_TRUE(c.covariance.isApprox(expected, 1e-15)) << c.covariance;
}

TEST(Pose2D, ThreeDimensionalRoundTrip) {
  const Pose2D p(1.5, -2.5, -2.0);
  EXPECT_TRUE(IsNearly(FromIsometry3d(ToIsometry3d(p)), p, 1e-12));
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  EXPECT_NEAR(YawFromQuaternion(q), 0.3, 1e-12);
}

}  // namespace
}  // namespace sar_slam::core
