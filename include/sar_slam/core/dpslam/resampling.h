// Particle weights and resampling for the DP-SLAM filter.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace sar_slam::core {

/// Normalises log-weights into weights that sum to 1 (subtracting the maximum first, so that
/// log-likelihoods of thousands of beams do not underflow). Non-finite log-weights get weight 0;
/// when none is finite every particle gets 1/N. Empty input gives empty output.
std::vector<double> NormalizeLogWeights(const std::vector<double>& log_weights);

/// Effective sample size 1 / Σ w² of normalised weights (Liu 1996): N for equal weights, 1 when one
/// particle holds all the weight.
double EffectiveSampleSize(const std::vector<double>& weights);

/// Systematic ("low variance") resampling (Thrun, Burgard & Fox, Probabilistic Robotics, table 4.4):
/// one uniform draw r in [0, 1/N), then the particles at r + k/N of the cumulative weight. Each
/// particle i is drawn floor(N w_i) or ceil(N w_i) times, so the expected count is exactly N w_i and
/// the spread is the smallest possible. @param weights normalised (sum 1, each >= 0).
/// @return the index of the parent of each of the N new particles, in increasing order.
std::vector<std::size_t> SystematicResample(const std::vector<double>& weights, std::mt19937_64& rng);

/// The particle to read the estimate from once a step's weights are in (`weights` normalised).
/// Without a resampling (`parents` empty) it is the heaviest, the first of equals. After one,
/// every weight is equal and no longer tells the best particle: it is then the first new particle
/// drawn from the heaviest parent that was drawn (`parents` as SystematicResample returned them).
/// Systematic resampling draws a particle of weight >= 1/N at least once, so that parent is the
/// heaviest particle itself unless rounding left it out.
std::size_t BestAfterStep(const std::vector<double>& weights, const std::vector<std::size_t>& parents);

/// Shifts the particles' log_weight so that the largest is 0: only their differences matter, and
/// this keeps them bounded. When none is finite (no particle is preferred, and -inf minus -inf
/// would be NaN from then on) every one becomes 0.
template <typename Particles>
void ShiftLogWeights(Particles& particles) {
  double max = -std::numeric_limits<double>::infinity();
  for (const auto& p : particles) {
    if (std::isfinite(p.log_weight)) max = std::max(max, p.log_weight);
  }
  for (auto& p : particles) p.log_weight = std::isfinite(max) ? p.log_weight - max : 0.0;
}

}  // namespace sar_slam::core
