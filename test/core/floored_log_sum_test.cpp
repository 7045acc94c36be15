#include "sar_slam/core/dpslam/floored_log_sum.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace sar_slam::core {
namespace {

// The per-value sum the accumulator stands for.
double PerValueSum(const std::vector<double>& values, double floor) {
  double sum = 0.0;
  for (double f : values) sum += f > std::exp(floor) ? std::log(f) : floor;
  return sum;
}

TEST(FlooredLogSum, EqualsTheSumOfFlooredLogs) {
  std::mt19937 prng(3);
  std::uniform_real_distribution<double> field(0.0, 1.0);
  std::vector<double> values(1000);
  for (double& f : values) f = field(prng);
  values[10] = 0.0;  // an endpoint with no obstacle in reach
  FlooredLogSum sum(-3.0);
  for (double f : values) sum.Add(f);
  const double expected = PerValueSum(values, -3.0);
  EXPECT_NEAR(sum.Total(), expected, 1e-12 * std::abs(expected));
}

TEST(FlooredLogSum, NoValuesSumToZero) { EXPECT_EQ(FlooredLogSum(-3.0).Total(), 0.0); }

TEST(FlooredLogSum, ADeepFloorDoesNotUnderflow) {
  // 1000 values at a floor of -50 would be e^-50000 as one product: the runs keep it finite.
  for (double floor : {-50.0, -600.0, -700.0}) {
    FlooredLogSum sum(floor);
    for (int i = 0; i < 1000; ++i) sum.Add(0.0);
    EXPECT_NEAR(sum.Total(), 1000 * floor, 1e-9 * 1000 * -floor) << "floor " << floor;
  }
}

}  // namespace
}  // namespace sar_slam::core
