#include "sar_slam/core/grid/occupancy_grid.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

namespace sar_slam::core {
namespace {

// A fixed 5 x 5 grid of 1 m cells with its origin at (0, 0).
GridOptions FixedFive() {
  GridOptions o;
  o.resolution = 1.0;
  o.fixed_size = true;
  o.width_m = 5.0;
  o.height_m = 5.0;
  o.origin_x = 0.0;
  o.origin_y = 0.0;
  return o;
}

LaserScan OneBeam(float range, float range_max = 10.0f) {
  LaserScan scan;
  scan.angle_min = 0.0f;
  scan.angle_increment = 0.01f;
  scan.range_min = 0.1f;
  scan.range_max = range_max;
  scan.ranges = {range};
  return scan;
}

// Cells need several observations before the map_server thresholds call them free: one miss
// (-0.4) gives p = 0.40, four give p = 0.17 < 0.196. Inserting the same scan four times makes
// every crossed cell free.
constexpr int kScansToClear = 4;

void InsertTimes(OccupancyGrid* grid, const std::vector<Beam>& beams, int times = kScansToClear) {
  for (int i = 0; i < times; ++i) grid->InsertScan(beams);
}

// '#' occupied, '.' free, ' ' unknown; the top line is the top row (row 4).
std::string Picture(const OccupancyGrid& grid) {
  std::string out;
  for (int row = grid.height() - 1; row >= 0; --row) {
    for (int col = 0; col < grid.width(); ++col) {
      switch (grid.State(CellIndex(col, row))) {
        case CellState::kOccupied:
          out += '#';
          break;
        case CellState::kFree:
          out += '.';
          break;
        case CellState::kUnknown:
          out += ' ';
          break;
      }
    }
    out += '\n';
  }
  return out;
}

TEST(OccupancyGrid, CoordinatesAtCellBorders) {
  GridOptions o = FixedFive();
  o.resolution = 0.5;
  o.origin_x = -1.0;
  const OccupancyGrid grid(o);
  EXPECT_EQ(grid.width(), 10);
  EXPECT_EQ(grid.WorldToCell({-1.0, 0.0}), CellIndex(0, 0));
  EXPECT_EQ(grid.WorldToCell({-0.5000001, 0.4999999}), CellIndex(0, 0));
  EXPECT_EQ(grid.WorldToCell({-0.5, 0.5}), CellIndex(1, 1));
  EXPECT_EQ(grid.WorldToCell({-1.0000001, 0.0}), CellIndex(-1, 0));
  EXPECT_FALSE(grid.Contains(CellIndex(-1, 0)));
  EXPECT_FALSE(grid.Contains(CellIndex(10, 0)));
  EXPECT_TRUE(grid.Contains(CellIndex(9, 9)));
  EXPECT_EQ(grid.CellCenter(CellIndex(1, 2)), Eigen::Vector2d(-0.25, 1.25));
}

TEST(OccupancyGrid, HitMarksEndAndClearsEveryCellBefore) {
  OccupancyGrid grid(FixedFive());
  // From the centre of cell (0, 2) straight along +x for 3.9 m: the end (4.4, 2.5) lies in cell
  // (4, 2); cells 0..3 of row 2 are crossed.
  const std::vector<Beam> beams = ScanToBeams(OneBeam(3.9f), Pose2D(0.5, 2.5, 0.0));
  const auto stats = grid.InsertScan(beams);
  EXPECT_EQ(stats.hits, 1u);
  // After one scan the crossed cells are observed but not yet free; one hit is already occupied.
  EXPECT_EQ(Picture(grid),
            "     \n"
            "     \n"
            "    #\n"
            "     \n"
            "     \n");
  EXPECT_TRUE(grid.Observed(CellIndex(1, 2)));
  EXPECT_FALSE(grid.Observed(CellIndex(1, 1)));
  InsertTimes(&grid, beams, kScansToClear - 1);
  EXPECT_EQ(Picture(grid),
            "     \n"
            "     \n"
            "....#\n"
            "     \n"
            "     \n");
  EXPECT_FLOAT_EQ(grid.LogOdds(CellIndex(4, 2)), 4 * 0.85f);
  EXPECT_FLOAT_EQ(grid.LogOdds(CellIndex(1, 2)), 4 * -0.4f);
}

TEST(OccupancyGrid, DiagonalBeamAndOncePerScanUpdates) {
  OccupancyGrid grid(FixedFive());
  LaserScan scan = OneBeam(std::sqrt(2.0f) * 4.0f);
  scan.angle_min = static_cast<float>(M_PI / 4.0);
  scan.ranges = {std::sqrt(2.0f) * 4.0f, std::sqrt(2.0f) * 4.0f};  // the same beam twice
  scan.angle_increment = 1e-7f;
  InsertTimes(&grid, ScanToBeams(scan, Pose2D(0.5, 0.5, 0.0)));
  EXPECT_EQ(Picture(grid),
            "    #\n"
            "   . \n"
            "  .  \n"
            " .   \n"
            ".    \n");
  // Two beams through the same cells in one scan update each cell once.
  EXPECT_FLOAT_EQ(grid.LogOdds(CellIndex(1, 1)), kScansToClear * -0.4f);
}

TEST(OccupancyGrid, NoReturnClearsOnlyUpToTheLimitAndMarksNothing) {
  GridOptions o = FixedFive();
  o.no_return_clear_distance = 2.0;
  OccupancyGrid grid(o);
  InsertTimes(&grid, ScanToBeams(OneBeam(std::numeric_limits<float>::infinity()), Pose2D(0.5, 0.5, 0.0)));
  EXPECT_EQ(Picture(grid),
            "     \n"
            "     \n"
            "     \n"
            "     \n"
            "...  \n");
  o.no_return_clear_distance = 0.0;
  OccupancyGrid untouched(o);
  const auto stats = untouched.InsertScan(ScanToBeams(OneBeam(std::numeric_limits<float>::infinity()), Pose2D(0.5, 0.5, 0.0)));
  EXPECT_EQ(stats.cleared_only, 1u);
  EXPECT_EQ(untouched.CountCells(CellState::kUnknown), 25u);
}

TEST(OccupancyGrid, InvalidAndTooCloseBeamsChangeNothing) {
  OccupancyGrid grid(FixedFive());
  LaserScan scan = OneBeam(std::numeric_limits<float>::quiet_NaN());
  scan.ranges.push_back(0.05f);
  scan.ranges.push_back(-std::numeric_limits<float>::infinity());
  const auto stats = grid.InsertScan(ScanToBeams(scan, Pose2D(2.5, 2.5, 0.0)));
  EXPECT_EQ(stats.ignored, 3u);
  EXPECT_EQ(grid.CountCells(CellState::kUnknown), 25u);
}

TEST(OccupancyGrid, LogOddsClampAndThresholds) {
  OccupancyGrid grid(FixedFive());
  for (int i = 0; i < 100; ++i) grid.Update(CellIndex(2, 2), 1.0f);
  EXPECT_FLOAT_EQ(grid.LogOdds(CellIndex(2, 2)), static_cast<float>(GridOptions{}.log_odds_max));
  EXPECT_EQ(grid.State(CellIndex(2, 2)), CellState::kOccupied);
  // A single small update leaves a cell in between: observed but neither free nor occupied.
  grid.Update(CellIndex(1, 1), 0.1f);
  EXPECT_TRUE(grid.Observed(CellIndex(1, 1)));
  EXPECT_EQ(grid.State(CellIndex(1, 1)), CellState::kUnknown);
  EXPECT_NEAR(grid.Probability(CellIndex(1, 1)), 1.0 - 1.0 / (1.0 + std::exp(0.1)), 1e-7);
  EXPECT_FALSE(grid.Update(CellIndex(5, 0), 1.0f));  // outside a fixed grid
}

TEST(OccupancyGrid, GrowsWithoutShiftingCells) {
  GridOptions o;
  o.resolution = 0.1;
  o.fixed_size = false;
  OccupancyGrid grid(o);
  EXPECT_EQ(grid.width(), 0);
  grid.InsertScan(ScanToBeams(OneBeam(1.0f), Pose2D(0.05, 0.05, 0.0)));
  const CellIndex hit = grid.WorldToCell({1.05, 0.05});
  ASSERT_EQ(grid.State(hit), CellState::kOccupied);
  // A scan far to the south-west grows the grid; the earlier hit stays at the same world position.
  grid.InsertScan(ScanToBeams(OneBeam(1.0f), Pose2D(-20.05, -30.05, M_PI)));
  EXPECT_EQ(grid.State(grid.WorldToCell({1.05, 0.05})), CellState::kOccupied);
  EXPECT_EQ(grid.State(grid.WorldToCell({-21.05, -30.05})), CellState::kOccupied);
  // The origin stays on the resolution lattice.
  EXPECT_NEAR(std::remainder(grid.origin().x(), 0.1), 0.0, 1e-9);
  EXPECT_NEAR(std::remainder(grid.origin().y(), 0.1), 0.0, 1e-9);
}

TEST(OccupancyGrid, MapDataValues) {
  OccupancyGrid grid(FixedFive());
  InsertTimes(&grid, ScanToBeams(OneBeam(3.9f), Pose2D(0.5, 2.5, 0.0)));
  grid.Update(CellIndex(0, 0), 0.1f);
  const MapData map = grid.ToMapData();
  EXPECT_EQ(map.width, 5);
  EXPECT_EQ(map.height, 5);
  EXPECT_EQ(map.at(4, 2), kMapOccupied);
  EXPECT_EQ(map.at(0, 2), kMapFree);
  EXPECT_EQ(map.at(4, 4), kMapUnknown);
  EXPECT_EQ(map.at(0, 0), 52);  // p = 0.525 rounds to 52
}

TEST(OccupancyGrid, RejectsInvalidOptions) {
  GridOptions o;
  o.resolution = -1.0;
  EXPECT_THROW(OccupancyGrid{o}, std::invalid_argument);
}

}  // namespace
}  // namespace sar_slam::core
