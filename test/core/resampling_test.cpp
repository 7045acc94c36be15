#include "sar_slam/core/dpslam/resampling.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace sar_slam::core {
namespace {

TEST(NormalizeLogWeights, HugeLogLikelihoodsDoNotUnderflow) {
  const std::vector<double> w = NormalizeLogWeights({-10000.0, -10000.0 + std::log(3.0)});
  EXPECT_NEAR(w[0], 0.25, 1e-11);  // -10000 + log 3 is only exact to ~2e-12
  EXPECT_NEAR(w[1], 0.75, 1e-11);
  const std::vector<double> with_nan = NormalizeLogWeights({std::nan(""), 0.0, -std::numeric_limits<double>::infinity()});
  EXPECT_EQ(with_nan, (std::vector<double>{0.0, 1.0, 0.0}));
  const std::vector<double> none = NormalizeLogWeights({std::nan(""), std::nan("")});
  EXPECT_EQ(none, (std::vector<double>{0.5, 0.5}));
  EXPECT_TRUE(NormalizeLogWeights({}).empty());
}

TEST(EffectiveSampleSize, Bounds) {
  EXPECT_DOUBLE_EQ(EffectiveSampleSize({0.25, 0.25, 0.25, 0.25}), 4.0);
  EXPECT_DOUBLE_EQ(EffectiveSampleSize({0.0, 1.0, 0.0}), 1.0);
  EXPECT_DOUBLE_EQ(EffectiveSampleSize({0.5, 0.5, 0.0}), 2.0);
}

TEST(SystematicResample, CountsAreFloorOrCeilOfNTimesWeight) {
  const std::vector<double> w = {0.05, 0.4, 0.0, 0.3, 0.25};  // N w = 0.25, 2, 0, 1.5, 1.25
  std::mt19937_64 rng(42);
  for (int trial = 0; trial < 1000; ++trial) {
    const std::vector<std::size_t> parents = SystematicResample(w, rng);
    ASSERT_EQ(parents.size(), 5u);
    std::vector<int> count(5, 0);
    for (std::size_t p : parents) ++count[p];
    for (std::size_t i = 0; i < 5; ++i) {
      const double expected = 5.0 * w[i];
      ASSERT_GE(count[i], static_cast<int>(std::floor(expected))) << "particle " << i;
      ASSERT_LE(count[i], static_cast<int>(std::ceil(expected))) << "particle " << i;
    }
    ASSERT_TRUE(std::is_sorted(parents.begin(), parents.end()));
  }
}

TEST(SystematicResample, PreservesTheWeightsExpectation) {
  // The mean number of copies of each particle over many draws is N w_i.
  const std::vector<double> w = {0.1, 0.2, 0.3, 0.4};
  std::mt19937_64 rng(7);
  std::vector<double> total(4, 0.0);
  const int trials = 20000;
  for (int t = 0; t < trials; ++t) {
    for (std::size_t p : SystematicResample(w, rng)) total[p] += 1.0;
  }
  for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(total[i] / trials, 4.0 * w[i], 0.01) << i;
}

TEST(SystematicResample, RoundingShortfallGoesToTheLast) {
  std::mt19937_64 rng(1);
  const std::vector<double> w = {1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0 - 1e-12};
  EXPECT_EQ(SystematicResample(w, rng), (std::vector<std::size_t>{0, 1, 2}));
  EXPECT_TRUE(SystematicResample({}, rng).empty());
}

TEST(BestAfterStep, IsTheHeaviestAndAfterAResamplingItsFirstCopy) {
  const std::vector<double> w = {0.1, 0.5, 0.1, 0.3};
  EXPECT_EQ(BestAfterStep(w, {}), 1u);
  EXPECT_EQ(BestAfterStep({0.25, 0.25, 0.25, 0.25}, {}), 0u);  // the first of equals
  // The parents in increasing order, as SystematicResample returns them: the heaviest parent's
  // first copy is the third new particle, not the first (a copy of particle 0).
  EXPECT_EQ(BestAfterStep(w, {0, 1, 1, 3}), 1u);
  EXPECT_EQ(BestAfterStep(w, {0, 0, 1, 1}), 2u);
  // Rounding left the heaviest out: the heaviest one drawn.
  EXPECT_EQ(BestAfterStep(w, {0, 2, 3, 3}), 2u);
  // Over seeded draws the index is always a copy of the heaviest parent.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<double> weights(12);
    double sum = 0.0;
    for (double& v : weights) sum += v = uniform(rng);
    for (double& v : weights) v /= sum;
    const std::vector<std::size_t> parents = SystematicResample(weights, rng);
    const std::size_t heaviest = BestAfterStep(weights, {});
    ASSERT_EQ(parents[BestAfterStep(weights, parents)], heaviest) << "trial " << trial;
  }
}

TEST(ShiftLogWeights, MakesTheLargestZeroAndNeverNaN) {
  struct P {
    double log_weight;
  };
  std::vector<P> particles = {{-5.0}, {-2.0}, {-std::numeric_limits<double>::infinity()}};
  ShiftLogWeights(particles);
  EXPECT_DOUBLE_EQ(particles[0].log_weight, -3.0);
  EXPECT_DOUBLE_EQ(particles[1].log_weight, 0.0);
  EXPECT_EQ(particles[2].log_weight, -std::numeric_limits<double>::infinity());
  // No finite weight at all: every particle alike, not -inf - (-inf) = NaN.
  std::vector<P> lost(3, P{-std::numeric_limits<double>::infinity()});
  ShiftLogWeights(lost);
  for (const P& p : lost) EXPECT_EQ(p.log_weight, 0.0);
}

}  // namespace
}  // namespace sar_slam::core
