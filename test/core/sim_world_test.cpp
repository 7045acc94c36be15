#include "sar_slam/core/sim/sim_world.h"

#include <gtest/gtest.h>

#include <cmath>

namespace sar_slam::core {
namespace {

// A 10 x 5 m room of 0.05 m cells from origin (-1, -2): the border row and column are walls.
MapData Room() {
  MapData map;
  map.resolution = 0.05;
  map.origin = Eigen::Vector3d(-1.0, -2.0, 0.0);
  map.width = 200;
  map.height = 100;
  map.cells.assign(static_cast<std::size_t>(map.width * map.height), kMapFree);
  for (int c = 0; c < map.width; ++c) map.at(c, 0) = map.at(c, map.height - 1) = kMapOccupied;
  for (int r = 0; r < map.height; ++r) map.at(0, r) = map.at(map.width - 1, r) = kMapOccupied;
  return map;
}

TEST(SimWorld, MapWallsAreCastExactlyAtTheCellBoundaries) {
  SimWorld world;
  // A closed ring of border cells: 2 runs per side (inner and outer boundary) = 8 faces.
  EXPECT_EQ(world.AddWallsFromMap(Room(), 2.5, 0), 8u);
  const Eigen::Vector2d o(3.0, 1.0);
  // Inner faces: x = -1 + 0.05 = -0.95 and x = -1 + 199 * 0.05 = 8.95; y = -1.95 and y = 2.95.
  EXPECT_NEAR(world.CastAtHeight(o, 0.0, 100.0, 0.3)->range, 5.95, 1e-12);
  EXPECT_NEAR(world.CastAtHeight(o, M_PI, 100.0, 0.3)->range, 3.95, 1e-12);
  EXPECT_NEAR(world.CastAtHeight(o, M_PI / 2.0, 100.0, 0.3)->range, 1.95, 1e-12);
  EXPECT_NEAR(world.CastAtHeight(o, -M_PI / 2.0, 100.0, 0.3)->range, 2.95, 1e-12);
  // Oblique beam to the far wall: 30 deg meets y = 2.95 at x = 3 + 1.95 / tan 30 < 8.95.
  EXPECT_NEAR(world.CastAtHeight(o, M_PI / 6.0, 100.0, 0.3)->range, 1.95 / std::sin(M_PI / 6.0), 1e-12);
  // Every surface along the ray, nearest first: the inner face, then the outer face one cell on.
  const auto all = world.CastAll(o, 0.0, 100.0);
  ASSERT_EQ(all.size(), 2u);
  EXPECT_NEAR(all[1].range - all[0].range, 0.05, 1e-12);
  EXPECT_NEAR(all[0].normal.x(), -1.0, 1e-15);  // facing the origin
}

TEST(SimWorld, ObliqueBoxAndCylinderAndHeights) {
  SimWorld world;
  // A 1 x 1 m box turned 45 deg at (5, 1): its left corner is at x = 5 - sqrt(2)/2.
  world.AddBox({5.0, 1.0}, M_PI / 4.0, 1.0, 1.0, 0.8, SurfaceKind::kDebris, 0);
  const Eigen::Vector2d o(3.0, 1.0);
  EXPECT_NEAR(world.CastAtHeight(o, 0.0, 100.0, 0.3)->range, 2.0 - std::sqrt(0.5), 1e-12);
  // Beam at 10 deg meets the lower-left face, on the line x - y = 4 - sqrt(2)/2.
  const double a = 10.0 * M_PI / 180.0, c = 4.0 - std::sqrt(0.5);
  const auto hit = world.CastAtHeight(o, a, 100.0, 0.3);
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->range, (c - 2.0) / (std::cos(a) - std::sin(a)), 1e-12);
  EXPECT_EQ(hit->kind, SurfaceKind::kDebris);
  // Lower than the beam plane: not seen.
  EXPECT_FALSE(world.CastAtHeight(o, 0.0, 100.0, 0.8).has_value());

  Cylinder cyl;
  cyl.centre = {0.0, 4.0};
  cyl.radius = 0.25;
  cyl.height = 0.5;
  cyl.object = 3;
  world.AddCylinder(cyl);
  const auto c_hit = world.CastAtHeight({0.0, 0.0}, M_PI / 2.0, 100.0, 0.3);
  ASSERT_TRUE(c_hit.has_value());
  EXPECT_NEAR(c_hit->range, 3.75, 1e-12);
  EXPECT_EQ(c_hit->object, 3);
  // Tangent-ish beam: the perpendicular distance from the ray to the centre is 4 sin(a) = 0.2 < 0.25.
  const double b = std::asin(0.2 / 4.0);
  EXPECT_NEAR(world.CastAtHeight({0.0, 0.0}, M_PI / 2.0 - b, 100.0, 0.3)->range,
              4.0 * std::cos(b) - std::sqrt(0.25 * 0.25 - 0.2 * 0.2), 1e-12);
  EXPECT_NEAR(world.Clearance({0.0, 3.0}, 0.3), 0.75, 1e-12);
}

TEST(SimWorldScan, LmsProfileGivesAnalyticRangesAndUrgDropsGrazingBeams) {
  SimWorld world;
  Face wall;
  wall.segment = {{0.5, -100.0}, {0.5, 100.0}};
  wall.height = 2.0;
  world.AddFace(wall);
  const LaserProfile lms = LaserProfile::SickLms200(361);
  ASSERT_EQ(lms.beams, 361);
  EXPECT_NEAR((lms.beams - 1) * lms.angle_increment, M_PI, 1e-12);
  const LaserScan scan = SimulateScan(world, Pose2D(), lms, 0.3, 1.0, nullptr);
  ASSERT_EQ(scan.ranges.size(), 361u);
  EXPECT_FLOAT_EQ(scan.angle_min, static_cast<float>(-M_PI / 2.0));
  for (std::size_t i = 1; i + 1 < scan.ranges.size(); ++i) {
    const double angle = lms.angle_min + static_cast<double>(i) * lms.angle_increment;
    const double expected = 0.5 / std::cos(angle);
    if (expected < lms.range_max) {
      EXPECT_FLOAT_EQ(scan.ranges[i], static_cast<float>(expected)) << i;
    }
  }
  EXPECT_EQ(SimulateScan(world, Pose2D(), LaserProfile::SickLms200(181), 0.3, 1.0, nullptr).ranges.size(), 181u);

  const LaserProfile urg = LaserProfile::HokuyoUrg04lx();
  const LaserScan u = SimulateScan(world, Pose2D(), urg, 0.3, 1.0, nullptr);
  ASSERT_EQ(u.ranges.size(), 683u);
  std::size_t dropped = 0;
  for (std::size_t i = 0; i < u.ranges.size(); ++i) {
    const double angle = urg.angle_min + static_cast<double>(i) * urg.angle_increment;
    if (std::abs(angle) >= 89.9 * M_PI / 180.0) {
      EXPECT_TRUE(std::isinf(u.ranges[i]) && u.ranges[i] > 0.0) << i;  // parallel to or away from the wall
    } else if (std::abs(angle) > 80.0 * M_PI / 180.0) {
      EXPECT_TRUE(std::isinf(u.ranges[i])) << "grazing beam " << i << " at " << angle * 180.0 / M_PI << " deg";
      ++dropped;
    } else {
      EXPECT_FLOAT_EQ(u.ranges[i], static_cast<float>(0.5 / std::cos(angle))) << i;
    }
  }
  // Beams k = 228 .. 255 steps of 0.3515625 deg from the centre (80.2 .. 89.6 deg) on either side.
  EXPECT_EQ(dropped, 2u * 28u);

  // Noise: about 1 % of the range for the URG, seeded.
  std::mt19937_64 rng(5);
  double sum_sq = 0.0;
  int n = 0;
  for (int k = 0; k < 20; ++k) {
    const LaserScan noisy = SimulateScan(world, Pose2D(), urg, 0.3, 1.0, &rng);
    for (std::size_t i = 0; i < noisy.ranges.size(); ++i) {
      if (!std::isfinite(noisy.ranges[i])) continue;
      const double rel = noisy.ranges[i] / u.ranges[i] - 1.0;
      sum_sq += rel * rel;
      ++n;
    }
  }
  EXPECT_NEAR(std::sqrt(sum_sq / n), 0.01, 0.0005);
}

}  // namespace
}  // namespace sar_slam::core
