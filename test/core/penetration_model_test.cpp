#include "sar_slam/core/dpslam/penetration_model.h"
#include "sar_slam/core/dpslam/scan_evidence.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>

namespace sar_slam::core {
namespace {

using Cells = std::map<std::pair<int, int>, CellEvidence>;

struct MapLookup {
  const Cells* cells;
  const CellEvidence* operator()(const LatticeCell& c) const {
    const auto it = cells->find({c.x(), c.y()});
    return it == cells->end() ? nullptr : &it->second;
  }
};

const CellEvidence& At(const Cells& cells, int x, int y) { return cells.at({x, y}); }

TEST(TraverseRay, HorizontalRayExactLengths) {
  const auto cells = TraverseRay({0.05, 0.05}, {0.35, 0.05}, 0.1);
  ASSERT_EQ(cells.size(), 4u);
  const double lengths[] = {0.05, 0.1, 0.1, 0.05}, exits[] = {0.05, 0.15, 0.25, 0.30};
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(cells[i].cell, LatticeCell(i, 0));
    EXPECT_NEAR(cells[i].length, lengths[i], 1e-12) << i;
    EXPECT_NEAR(cells[i].exit_distance, exits[i], 1e-12) << i;
  }
}

TEST(TraverseRay, ThroughACornerAndBackwards) {
  const auto diagonal = TraverseRay({0.05, 0.05}, {0.25, 0.25}, 0.1);
  ASSERT_EQ(diagonal.size(), 3u);  // (0,0), (1,1), (2,2): the corner-touched cells are skipped
  EXPECT_EQ(diagonal[1].cell, LatticeCell(1, 1));
  EXPECT_NEAR(diagonal[1].length, 0.1 * std::sqrt(2.0), 1e-12);
  const auto back = TraverseRay({0.05, -0.05}, {-0.15, -0.05}, 0.1);
  ASSERT_EQ(back.size(), 3u);
  EXPECT_EQ(back[0].cell, LatticeCell(0, -1));
  EXPECT_EQ(back[2].cell, LatticeCell(-2, -1));
  EXPECT_NEAR(back[2].length, 0.05, 1e-12);
  EXPECT_TRUE(TraverseRay({1.0, 1.0}, {1.0, 1.0}, 0.1).empty());
}

TEST(TraverseRay, LengthsSumToTheSegmentAndCellsAreAdjacent) {
  std::mt19937 prng(42);
  std::uniform_real_distribution<double> coord(-3.0, 3.0);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector2d a(coord(prng), coord(prng)), b(coord(prng), coord(prng));
    const auto cells = TraverseRay(a, b, 0.05);
    double sum = 0.0;
    for (std::size_t k = 0; k < cells.size(); ++k) {
      sum += cells[k].length;
      if (k > 0) {
        ASSERT_LE((cells[k].cell - cells[k - 1].cell).cwiseAbs().sum(), 2);
      }
    }
    ASSERT_NEAR(sum, (b - a).norm(), 1e-9);
    ASSERT_EQ(cells.back().cell, LatticeCell(static_cast<int>(std::floor(b.x() / 0.05)), static_cast<int>(std::floor(b.y() / 0.05))));
  }
}

TEST(PenetrationModel, MeanFreePathIncludesThePrior) {
  const PenetrationModel model(PenetrationModelOptions{});
  const CellEvidence e{2.0f, 3.0f};
  EXPECT_DOUBLE_EQ(model.MeanFreePath(&e), 2.5 / 3.5);
  EXPECT_DOUBLE_EQ(model.MeanFreePath(nullptr), 1.0);
  EXPECT_DOUBLE_EQ(model.StopProbability(nullptr, 0.05), 1.0 - std::exp(-0.05));
}

TEST(PenetrationModel, BeamLikelihoodHandComputed) {
  PenetrationModelOptions o;
  o.range_sigma = 0.01;  // window 0.03 m: only the third cell is near the reading
  const PenetrationModel model(o);
  Cells cells;
  cells[{1, 0}] = {1.5f, 0.0f};  // rho = 2.0 / 0.5 = 4 m: nearly transparent
  cells[{2, 0}] = {0.0f, 9.5f};  // rho = 0.5 / 10 = 0.05 m: a wall
  const double ll = model.BeamLogLikelihood(MapLookup{&cells}, {0.05, 0.05}, {1.0, 0.0}, 0.2, 5.0, 0.1);
  // Cells crossed up to 0.23 m: (0,0) 0.05 m unknown, (1,0) 0.1 m, (2,0) 0.08 m centred at 0.19 m.
  const double survive = std::exp(-0.05 / 1.0) * std::exp(-0.1 / 4.0);
  const double stop = 1.0 - std::exp(-0.08 / 0.05);
  const double gauss = std::exp(-0.5 * std::pow((0.2 - 0.19) / 0.01, 2)) / (std::sqrt(2.0 * M_PI) * 0.01);
  EXPECT_NEAR(ll, std::log(0.95 * survive * stop * gauss + 0.05 / 5.0), 1e-9);
}

TEST(PenetrationModel, WallAtTheReadingBeatsAWallElsewhere) {
  const PenetrationModel model(PenetrationModelOptions{});
  Cells near, far;
  for (int y = -2; y <= 2; ++y) {
    near[{60, y}] = {0.1f, 20.0f};  // a wall at x = 3.0..3.05 (cells of 0.05 m)
    far[{66, y}] = {0.1f, 20.0f};   // the same wall 0.3 m further
  }
  const auto ll = [&](const Cells& cells) {
    return model.BeamLogLikelihood(MapLookup{&cells}, {0.025, 0.025}, {1.0, 0.0}, 3.0, 5.6, 0.05);
  };
  // Hand computation: both beams survive 3 m of unknown cells (e^-3); near then stops in the wall
  // cell (p ~ 1, at 0.5 sigma: log p = -1.07), far only in unknown cells (p 0.049 each: -2.88).
  EXPECT_NEAR(ll(near), -1.0688, 1e-3);
  EXPECT_NEAR(ll(far), -2.8773, 1e-3);
  // The unexplained share bounds how bad one beam can be: log(0.05 / 5.6).
  EXPECT_GE(ll(far), std::log(0.05 / 5.6));
}

TEST(PenetrationModel, InsertHitAndPassAccumulateDistanceAndStops) {
  const PenetrationModel model(PenetrationModelOptions{});
  Cells cells;
  const auto write = [&](const LatticeCell& c, const CellEvidence& e) { cells[{c.x(), c.y()}] = e; };
  const auto add = AddThrough(MapLookup{&cells}, write);
  model.InsertHit(add, {0.05, 0.05}, {0.25, 0.05}, 0.1);
  ASSERT_EQ(cells.size(), 3u);
  EXPECT_FLOAT_EQ(At(cells, 0, 0).distance, 0.05f);
  EXPECT_FLOAT_EQ(At(cells, 1, 0).distance, 0.1f);
  EXPECT_FLOAT_EQ(At(cells, 2, 0).distance, 0.05f);
  EXPECT_FLOAT_EQ(At(cells, 2, 0).stops, 1.0f);
  EXPECT_FLOAT_EQ(At(cells, 1, 0).stops, 0.0f);
  model.InsertPass(add, {0.05, 0.05}, {0.25, 0.05}, 0.1);
  EXPECT_FLOAT_EQ(At(cells, 2, 0).distance, 0.1f);
  EXPECT_FLOAT_EQ(At(cells, 2, 0).stops, 1.0f);  // a pass adds no stop
}

TEST(PenetrationModel, RejectsBadOptions) {
  PenetrationModelOptions o;
  o.range_sigma = 0.0;
  EXPECT_THROW(PenetrationModel{o}, std::invalid_argument);
  o = PenetrationModelOptions{};
  o.unexplained_fraction = 1.0;
  EXPECT_FALSE(o.Validate().ok());
}

}  // namespace
}  // namespace sar_slam::core
