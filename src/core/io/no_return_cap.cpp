#include "sar_slam/core/io/no_return_cap.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace sar_slam::core {

std::string NoReturnCap::Describe() const {
  std::ostringstream text;
  switch (source) {
    case CapSource::kNone:
      return "none";
    case CapSource::kOverride:
      text << value << " m (--max-range)";
      break;
    case CapSource::kDetected:
      text << value << " m (detected: " << occurrences << " readings)";
      break;
  }
  return text.str();
}

std::string CapDetectionOptions::Validate() const {
  if (!(band_fraction >= 0.0 && band_fraction < 1.0)) return "band_fraction must be in [0, 1)";
  if (min_count < 1) return "min_count must be at least 1";
  if (!(dominance >= 1.0)) return "dominance must be at least 1";
  if (!(merge_tolerance >= 0.0 && merge_tolerance <= 1e-3)) return "merge_tolerance must be in [0, 1e-3]";
  return "";
}

void ReadingHistogram::Add(double reading) {
  if (!std::isfinite(reading) || reading < 0.0) return;
  ++counts_[reading];
  ++total_;
}

std::optional<double> ReadingHistogram::largest() const {
  if (counts_.empty()) return std::nullopt;
  return counts_.rbegin()->first;
}

NoReturnCap ChooseNoReturnCap(const ReadingHistogram& histogram, std::optional<double> override_cap,
                              const CapDetectionOptions& options) {
  const std::string invalid = options.Validate();
  if (!invalid.empty()) throw std::invalid_argument("cap detection options: " + invalid);
  NoReturnCap cap;
  if (override_cap) {
    if (!std::isfinite(*override_cap) || *override_cap <= 0.0) {
      throw std::invalid_argument("the no-return cap (--max-range) must be a positive finite number of metres");
    }
    cap.source = CapSource::kOverride;
    cap.value = *override_cap;
    return cap;
  }
  const std::optional<double> largest = histogram.largest();
  if (!largest || *largest <= 0.0) return cap;

  // Groups the values of the band into runs of near-equal values; the largest run is the candidate.
  const double band_floor = *largest * (1.0 - options.band_fraction);
  double mode = *largest;
  std::size_t mode_count = 0;
  std::size_t runner_up = 0;
  double run_low = 0.0;
  double run_last = 0.0;
  std::size_t run_count = 0;
  const auto close_run = [&]() {
    if (run_count > mode_count) {
      runner_up = mode_count;
      mode = run_low;
      mode_count = run_count;
    } else if (run_count > runner_up) {
      runner_up = run_count;
    }
  };
  for (auto it = histogram.counts().lower_bound(band_floor); it != histogram.counts().end(); ++it) {
    const bool joins = run_count > 0 && it->first - run_last <= options.merge_tolerance * it->first;
    if (!joins) {
      if (run_count > 0) close_run();
      run_low = it->first;
      run_count = 0;
    }
    run_last = it->first;
    run_count += it->second;
  }
  if (run_count > 0) close_run();
  if (mode_count < options.min_count) return cap;
  if (static_cast<double>(mode_count) < options.dominance * static_cast<double>(runner_up)) return cap;
  cap.source = CapSource::kDetected;
  cap.value = mode;
  cap.occurrences = mode_count;
  return cap;
}

float ApplyNoReturnCap(double reading, const NoReturnCap& cap) {
  if (cap.active() && reading >= cap.value) return std::numeric_limits<float>::infinity();
  return static_cast<float>(reading);
}

}  // namespace sar_slam::core
