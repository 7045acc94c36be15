#include "sar_slam/core/grid/grid_options.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace sar_slam::core {
namespace {

using Strings = std::vector<std::string>;

TEST(GridOptions, DefaultsAreValidAndDocumented) {
  const GridOptions options;
  EXPECT_TRUE(options.Validate().ok()) << options.Validate().message();
  EXPECT_EQ(options.resolution, 0.05);
  EXPECT_FALSE(options.fixed_size);
  EXPECT_EQ(options.log_odds_hit, 0.85);
  EXPECT_EQ(options.log_odds_miss, -0.4);
  EXPECT_EQ(options.log_odds_min, -5.0);
  EXPECT_EQ(options.log_odds_max, 5.0);
  EXPECT_EQ(options.no_return_clear_distance, 4.0);
  EXPECT_EQ(options.max_usable_range, 0.0);
  EXPECT_EQ(options.occupied_threshold, 0.65);
  EXPECT_EQ(options.free_threshold, 0.196);
  // Every field is declared, each with a doc string.
  const std::vector<DeclaredOption> declared = GridOptions::Schema().Declared("grid");
  ASSERT_EQ(declared.size(), 14u);
  for (const DeclaredOption& option : declared) EXPECT_FALSE(option.info.doc.empty()) << option.key;
  EXPECT_NE(GridOptions::Schema().Describe("grid").find(
                "  grid/resolution (double, default 0.05, range (0, 10]): cell size in metres\n"),
            std::string::npos);
}

TEST(GridOptions, HitMustBePositiveAndMissNegative) {
  GridOptions options;
  options.log_odds_hit = 0.0;
  options.log_odds_miss = 0.0;
  EXPECT_EQ(options.Validate().problems(),
            (Strings{"parameter 'log_odds_hit' = 0.0 is out of range (0, 10]: log-odds added to the end cell of a hit",
                     "parameter 'log_odds_miss' = 0.0 is out of range [-10, 0): log-odds added to each cell a beam "
                     "passes through"}));
}

TEST(GridOptions, ClampsMustBeOrdered) {
  GridOptions options;
  options.log_odds_min = 5.0;
  options.log_odds_max = 5.0;
  EXPECT_EQ(options.Validate().problems(),
            (Strings{"parameters must satisfy log_odds_min < log_odds_max: 'log_odds_min' = 5.0, 'log_odds_max' = 5.0",
                     "parameters must satisfy log_odds_min < log(free_threshold / (1 - free_threshold)): "
                     "'log_odds_min' = 5.0, 'free_threshold' = 0.196"}));
}

TEST(GridOptions, FreeThresholdMustBeBelowOccupied) {
  GridOptions options;
  options.free_threshold = 0.65;
  EXPECT_EQ(options.Validate().problems(),
            Strings{"parameters must satisfy free_threshold < occupied_threshold: 'free_threshold' = 0.65, "
                    "'occupied_threshold' = 0.65"});
  options.free_threshold = 0.649;
  EXPECT_TRUE(options.Validate().ok());
}

TEST(GridOptions, ClampMustLetACellBecomeOccupied) {
  // logit(0.65) = 0.619: a cell clamped at 0.6 could never be shown occupied.
  GridOptions options;
  options.log_odds_max = 0.6;
  EXPECT_EQ(options.Validate().problems(),
            Strings{"parameters must satisfy log_odds_max > log(occupied_threshold / (1 - occupied_threshold)): "
                    "'log_odds_max' = 0.6, 'occupied_threshold' = 0.65"});
  options.log_odds_max = 0.62;
  EXPECT_TRUE(options.Validate().ok());
}

TEST(GridOptions, FixedGridMustHoldACell) {
  GridOptions options;
  options.width_m = 0.01;  // smaller than a cell: fine while the grid grows
  EXPECT_TRUE(options.Validate().ok());
  options.fixed_size = true;
  EXPECT_EQ(options.Validate().problems(),
            Strings{"parameters must satisfy a fixed grid is at least one cell wide and high (width_m, height_m >= "
                    "resolution): 'fixed_size' = true, 'width_m' = 0.01, 'height_m' = 100.0, 'resolution' = 0.05"});
  options.width_m = 0.05;
  EXPECT_TRUE(options.Validate().ok());
}

TEST(GridOptions, ResolutionBoundaries) {
  ParamMap params;
  params.Set("grid/resolution", 10.0);
  EXPECT_TRUE(LoadOptions<GridOptions>(params, "grid").ok());
  params.Set("grid/resolution", -0.05);
  EXPECT_EQ(LoadOptions<GridOptions>(params, "grid").error(),
            "parameter 'grid/resolution' = -0.05 is out of range (0, 10]: cell size in metres");
}

TEST(GridOptions, DistancesMayBeZeroButNotNegative) {
  ParamMap params;
  params.Set("grid/no_return_clear_distance", std::int64_t{0});
  params.Set("grid/max_usable_range", 0.0);
  Result<GridOptions> options = LoadOptions<GridOptions>(params, "grid");
  ASSERT_TRUE(options.ok()) << options.error();
  EXPECT_EQ(options.value().no_return_clear_distance, 0.0);
  params.Set("grid/max_usable_range", -1.0);
  EXPECT_EQ(LoadOptions<GridOptions>(params, "grid").error(),
            "parameter 'grid/max_usable_range' = -1.0 is out of range [0, 1000]: hits farther than this (metres) "
            "are treated as no-return beams; 0 = the scan's range_max");
}

TEST(GridOptions, DefaultsYamlLoadsBackToTheDefaults) {
  Result<ParamMap> params = ParamMapFromYaml(GridOptions::Schema().Defaults("grid"));
  ASSERT_TRUE(params.ok()) << params.error();
  Result<GridOptions> options = LoadOptions<GridOptions>(params.value(), "grid");
  ASSERT_TRUE(options.ok()) << options.error();
  EXPECT_EQ(params.value().size(), 14u);
  EXPECT_EQ(options.value().free_threshold, 0.196);
  EXPECT_EQ(options.value().origin_x, -50.0);
}

}  // namespace
}  // namespace sar_slam::core
