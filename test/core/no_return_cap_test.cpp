#include "sar_slam/core/io/no_return_cap.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace sar_slam::core {
namespace {

ReadingHistogram Histogram(std::initializer_list<std::pair<double, int>> counts) {
  ReadingHistogram histogram;
  for (const auto& [value, count] : counts) {
    for (int i = 0; i < count; ++i) histogram.Add(value);
  }
  return histogram;
}

TEST(ChooseNoReturnCap, TheModeOfTheTopBandIsTheCap) {
  // DP-SLAM loop5's top values: 8.191 x72, 8.187 x186, 8.183 x6468, 8.178 x1.
  const NoReturnCap cap = ChooseNoReturnCap(Histogram({{8.191, 72}, {8.187, 186}, {8.183, 6468}, {8.178, 1}, {3.0, 500}}),
                                            std::nullopt);
  EXPECT_EQ(cap.source, CapSource::kDetected);
  EXPECT_DOUBLE_EQ(cap.value, 8.183);
  EXPECT_EQ(cap.occurrences, 6468u);
  EXPECT_EQ(cap.Describe(), "8.183 m (detected: 6468 readings)");
  // Readings at and above the cap are no-returns; just below is a measurement.
  EXPECT_EQ(ApplyNoReturnCap(8.183, cap), std::numeric_limits<float>::infinity());
  EXPECT_EQ(ApplyNoReturnCap(8.191, cap), std::numeric_limits<float>::infinity());
  EXPECT_EQ(ApplyNoReturnCap(8.178, cap), 8.178f);
}

TEST(ChooseNoReturnCap, PrintNoiseCountsAsOneValue) {
  // loop5 as written: the cap 8.183 appears as 8.183000 and 8.183001, 8.191 as three spellings.
  const NoReturnCap cap = ChooseNoReturnCap(Histogram({{8.191001, 3},
                                                       {8.191, 67},
                                                       {8.190999, 2},
                                                       {8.187, 186},
                                                       {8.183001, 5464},
                                                       {8.183, 1004},
                                                       {8.178, 1}}),
                                            std::nullopt);
  EXPECT_EQ(cap.source, CapSource::kDetected);
  EXPECT_DOUBLE_EQ(cap.value, 8.183);  // the lowest spelling, so all of them are no-returns
  EXPECT_EQ(cap.occurrences, 6468u);
  EXPECT_EQ(ApplyNoReturnCap(8.183, cap), std::numeric_limits<float>::infinity());
  // Without merging, 8.183001 would be the cap and the 1004 readings of 8.183000 hits.
  CapDetectionOptions exact;
  exact.merge_tolerance = 0.0;
  const NoReturnCap split = ChooseNoReturnCap(Histogram({{8.183001, 5464}, {8.183, 1004}}), std::nullopt, exact);
  EXPECT_DOUBLE_EQ(split.value, 8.183001);
  EXPECT_EQ(split.occurrences, 5464u);
  // Readings a millimetre apart are never merged.
  const NoReturnCap mm = ChooseNoReturnCap(Histogram({{81.83, 100}, {81.829, 30}}), std::nullopt);
  EXPECT_EQ(mm.source, CapSource::kNone);  // 100 < 5 x 30: two distinct values compete
}

TEST(ChooseNoReturnCap, MinCountBoundary) {
  EXPECT_EQ(ChooseNoReturnCap(Histogram({{50.0, 10}, {3.0, 7}}), std::nullopt).source, CapSource::kDetected);
  EXPECT_EQ(ChooseNoReturnCap(Histogram({{50.0, 9}, {3.0, 7}}), std::nullopt).source, CapSource::kNone);
}

TEST(ChooseNoReturnCap, DominanceBoundary) {
  // Band [49.5, 50]: 50 must occur 5 times as often as the runner-up 49.9.
  EXPECT_EQ(ChooseNoReturnCap(Histogram({{50.0, 15}, {49.9, 3}}), std::nullopt).source, CapSource::kDetected);
  EXPECT_EQ(ChooseNoReturnCap(Histogram({{50.0, 14}, {49.9, 3}}), std::nullopt).source, CapSource::kNone);
  // 49.4 is outside the band and does not compete.
  EXPECT_EQ(ChooseNoReturnCap(Histogram({{50.0, 14}, {49.4, 30}}), std::nullopt).source, CapSource::kDetected);
}

TEST(ChooseNoReturnCap, AFarWallSpreadOverManyValuesIsNoCap) {
  ReadingHistogram histogram;
  for (int i = 0; i < 40; ++i) histogram.Add(25.0 + 0.01 * (i % 20));
  EXPECT_EQ(ChooseNoReturnCap(histogram, std::nullopt).source, CapSource::kNone);
}

TEST(ChooseNoReturnCap, OverrideWinsAndIsValidated) {
  const NoReturnCap cap = ChooseNoReturnCap(Histogram({{50.0, 100}}), 30.0);
  EXPECT_EQ(cap.source, CapSource::kOverride);
  EXPECT_DOUBLE_EQ(cap.value, 30.0);
  EXPECT_EQ(cap.Describe(), "30 m (--max-range)");
  EXPECT_EQ(ApplyNoReturnCap(30.0, cap), std::numeric_limits<float>::infinity());
  EXPECT_EQ(ApplyNoReturnCap(29.99, cap), 29.99f);
  EXPECT_THROW(ChooseNoReturnCap(ReadingHistogram(), -1.0), std::invalid_argument);
  EXPECT_THROW(ChooseNoReturnCap(ReadingHistogram(), std::numeric_limits<double>::infinity()), std::invalid_argument);
}

TEST(ChooseNoReturnCap, EmptyAndInvalidOptions) {
  const NoReturnCap none = ChooseNoReturnCap(ReadingHistogram(), std::nullopt);
  EXPECT_EQ(none.source, CapSource::kNone);
  EXPECT_EQ(none.Describe(), "none");
  EXPECT_EQ(ApplyNoReturnCap(1e6, none), 1e6f);
  CapDetectionOptions options;
  options.band_fraction = 1.0;
  EXPECT_EQ(options.Validate(), "band_fraction must be in [0, 1)");
  EXPECT_THROW(ChooseNoReturnCap(ReadingHistogram(), std::nullopt, options), std::invalid_argument);
}

TEST(ReadingHistogram, IgnoresNonFiniteAndNegative) {
  ReadingHistogram histogram;
  histogram.Add(std::nan(""));
  histogram.Add(-1.0);
  histogram.Add(std::numeric_limits<double>::infinity());
  EXPECT_EQ(histogram.total(), 0u);
  EXPECT_FALSE(histogram.largest().has_value());
  histogram.Add(2.5);
  EXPECT_EQ(histogram.largest(), std::optional<double>(2.5));
}

}  // namespace
}  // namespace sar_slam::core
