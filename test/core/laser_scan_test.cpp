#include "sar_slam/core/sensors/laser_scan.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace sar_slam::core {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

LaserScan FourBeamScan() {
  LaserScan scan;
  scan.angle_min = -static_cast<float>(M_PI / 2.0);
  scan.angle_increment = static_cast<float>(M_PI / 2.0);
  scan.range_min = 0.1f;
  scan.range_max = 10.0f;
  return scan;
}

TEST(ClassifyRange, Rep117EveryCase) {
  EXPECT_EQ(ClassifyRange(5.0f, 0.1f, 10.0f), BeamKind::kHit);
  EXPECT_EQ(ClassifyRange(0.1f, 0.1f, 10.0f), BeamKind::kHit);   // range_min inclusive
  EXPECT_EQ(ClassifyRange(10.0f, 0.1f, 10.0f), BeamKind::kHit);  // range_max inclusive
  EXPECT_EQ(ClassifyRange(std::nextafter(0.1f, 0.0f), 0.1f, 10.0f), BeamKind::kTooClose);
  EXPECT_EQ(ClassifyRange(std::nextafter(10.0f, 11.0f), 0.1f, 10.0f), BeamKind::kNoReturn);
  EXPECT_EQ(ClassifyRange(kInf, 0.1f, 10.0f), BeamKind::kNoReturn);
  EXPECT_EQ(ClassifyRange(-kInf, 0.1f, 10.0f), BeamKind::kTooClose);
  EXPECT_EQ(ClassifyRange(std::numeric_limits<float>::quiet_NaN(), 0.1f, 10.0f), BeamKind::kInvalid);
}

TEST(ScanToBeams, GeometryWithMountAndEveryKind) {
  LaserScan scan = FourBeamScan();
  scan.ranges = {2.0f, kInf, std::numeric_limits<float>::quiet_NaN(), 0.05f};
  // Sensor at (1, 1) facing +y: beam 0 (-90 deg) points along +x, beam 1 along +y.
  const Pose2D sensor(1.0, 1.0, M_PI / 2.0);
  BeamCounts counts;
  const std::vector<Beam> beams = ScanToBeams(scan, sensor, &counts);
  ASSERT_EQ(beams.size(), 4u);
  EXPECT_EQ(beams[0].kind, BeamKind::kHit);
  EXPECT_NEAR(beams[0].end.x(), 3.0, 1e-6);
  EXPECT_NEAR(beams[0].end.y(), 1.0, 1e-6);
  EXPECT_EQ(beams[1].kind, BeamKind::kNoReturn);
  EXPECT_DOUBLE_EQ(beams[1].range, 10.0);
  EXPECT_NEAR(beams[1].end.x(), 1.0, 1e-6);
  EXPECT_NEAR(beams[1].end.y(), 11.0, 1e-6);
  EXPECT_EQ(beams[2].kind, BeamKind::kInvalid);
  EXPECT_EQ(beams[3].kind, BeamKind::kTooClose);
  EXPECT_EQ(counts.hits, 1u);
  EXPECT_EQ(counts.no_return, 1u);
  EXPECT_EQ(counts.invalid, 1u);
  EXPECT_EQ(counts.too_close, 1u);

  const std::vector<Eigen::Vector2d> points = ScanToPoints(scan, sensor);
  ASSERT_EQ(points.size(), 1u);
  EXPECT_NEAR(points[0].x(), 3.0, 1e-6);
}

TEST(ValidateScan, NamesTheBadField) {
  LaserScan scan = FourBeamScan();
  scan.ranges = {1.0f};
  EXPECT_EQ(ValidateScan(scan), "");
  scan.angle_increment = 0.0f;
  EXPECT_EQ(ValidateScan(scan), "angle_increment must be finite and non-zero (got 0)");
  scan = FourBeamScan();
  scan.ranges = {1.0f};
  scan.range_min = 12.0f;
  EXPECT_EQ(ValidateScan(scan), "range_min must be in [0, range_max) (got 12, range_max 10)");
  scan = FourBeamScan();
  scan.ranges = {1.0f, 2.0f};
  scan.intensities = {1.0f};
  EXPECT_EQ(ValidateScan(scan), "intensities has 1 values for 2 ranges");
  scan.intensities.clear();
  scan.ranges.clear();
  EXPECT_EQ(ValidateScan(scan), "scan has no beams");
}

}  // namespace
}  // namespace sar_slam::core
