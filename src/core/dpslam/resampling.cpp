#include "sar_slam/core/dpslam/resampling.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sar_slam::core {

std::vector<double> NormalizeLogWeights(const std::vector<double>& log_weights) {
  std::vector<double> w(log_weights.size(), 0.0);
  if (w.empty()) return w;
  double max = -std::numeric_limits<double>::infinity();
  for (double l : log_weights) {
    if (std::isfinite(l)) max = std::max(max, l);
  }
  if (!std::isfinite(max)) {
    std::fill(w.begin(), w.end(), 1.0 / static_cast<double>(w.size()));
    return w;
  }
  double sum = 0.0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    w[i] = std::isfinite(log_weights[i]) ? std::exp(log_weights[i] - max) : 0.0;
    sum += w[i];
  }
  for (double& v : w) v /= sum;
  return w;
}

double EffectiveSampleSize(const std::vector<double>& weights) {
  double sum_sq = 0.0;
  for (double w : weights) sum_sq += w * w;
  return sum_sq > 0.0 ? 1.0 / sum_sq : 0.0;
}

std::vector<std::size_t> SystematicResample(const std::vector<double>& weights, std::mt19937_64& rng) {
  const std::size_t n = weights.size();
  std::vector<std::size_t> parents;
  if (n == 0) return parents;
  parents.reserve(n);
  const double step = 1.0 / static_cast<double>(n);
  double target = std::uniform_real_distribution<double>(0.0, step)(rng);
  double cumulative = weights[0];
  std::size_t i = 0;
  for (std::size_t k = 0; k < n; ++k) {
    // Rounding can leave the cumulative sum a hair below 1: the last particle takes the remainder.
    while (target > cumulative && i + 1 < n) cumulative += weights[++i];
    parents.push_back(i);
    target += step;
  }
  return parents;
}

std::size_t BestAfterStep(const std::vector<double>& weights, const std::vector<std::size_t>& parents) {
  if (parents.empty()) return static_cast<std::size_t>(std::max_element(weights.begin(), weights.end()) - weights.begin());
  std::size_t best = 0;
  for (std::size_t k = 1; k < parents.size(); ++k) {
    if (weights[parents[k]] > weights[parents[best]]) best = k;
  }
  return best;
}

}  // namespace sar_slam::core
