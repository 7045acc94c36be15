// The no-return cap of a laser log: many loggers write a beam that saw nothing as the sensor's
// saturation value (the Intel and ACES CARMEN logs use 81.83 m and 50.0 m, Malaga 81.9 m, DP-SLAM's
// loop5 8.183 m). Such a reading is not an obstacle at that distance. REP-117 says how to publish it:
// +inf ("no return within range"). This header finds the cap of a log and applies it.
//
// Detection rule (robust to a renamed file, and needs no table of known logs): the cap is the most
// frequent value among the readings in the top `band_fraction` of the log's largest reading, provided
// it occurs at least `min_count` times and at least `dominance` times as often as any other value in
// that band. A real far wall is hit at varying ranges, so its readings spread over many values; a
// saturated sensor writes one value over and over. "One value" allows for print noise: loop5 writes
// its 8.183 m cap as 8.183000 and 8.183001, so values closer than `merge_tolerance` (relative) to
// their neighbour count as one, and the cap is the lowest of them. When no value qualifies the log
// has no cap and every reading stays a measurement.
#pragma once

#include <cstddef>
#include <limits>
#include <map>
#include <optional>
#include <string>

namespace sar_slam::core {

/// Where the cap of a log came from.
enum class CapSource {
  kNone,      ///< no cap: every finite reading is a measurement
  kOverride,  ///< given by the user (--max-range)
  kDetected,  ///< found in the data by the rule above
};

struct NoReturnCap {
  CapSource source = CapSource::kNone;
  /// Readings >= value are no-returns (+inf); +inf when source is kNone.
  double value = std::numeric_limits<double>::infinity();
  /// kDetected: how many readings equal the cap (within the merge tolerance).
  std::size_t occurrences = 0;

  bool active() const { return source != CapSource::kNone; }
  /// "81.83 m (detected: 4172 readings)", "50 m (--max-range)", "none".
  std::string Describe() const;
};

struct CapDetectionOptions {
  double band_fraction = 0.01;  ///< the band searched: [largest * (1 - band_fraction), largest]
  std::size_t min_count = 10;   ///< a cap must occur at least this many times
  double dominance = 5.0;       ///< ... and this many times more often than any other value in the band
  /// Values within merge_tolerance * value of their neighbour are one value (print noise). 1e-5 merges
  /// the 1e-6 m noise of a six-decimal print and never two readings a millimetre apart below 100 m.
  double merge_tolerance = 1e-5;

  /// "" when usable, else a sentence naming the field (band_fraction in [0, 1), min_count >= 1,
  /// dominance >= 1, merge_tolerance in [0, 1e-3]).
  std::string Validate() const;
};

/// Exact-value counts of the readings of a log (the input of DetectNoReturnCap).
class ReadingHistogram {
 public:
  /// Counts one reading; non-finite and negative readings are ignored.
  void Add(double reading);
  std::size_t total() const { return total_; }
  /// The largest reading added; nullopt when none was.
  std::optional<double> largest() const;
  const std::map<double, std::size_t>& counts() const { return counts_; }

 private:
  std::map<double, std::size_t> counts_;
  std::size_t total_ = 0;
};

/// The cap of a log: `override_cap` when given (must be finite and > 0), else the detected one.
/// @throws std::invalid_argument if `options` does not validate or `override_cap` is not finite and
///         positive.
NoReturnCap ChooseNoReturnCap(const ReadingHistogram& histogram, std::optional<double> override_cap,
                              const CapDetectionOptions& options = {});

/// The range to publish for one reading: +inf when the cap is active and reading >= cap, else the
/// reading (as float, the type of sensor_msgs/LaserScan ranges).
float ApplyNoReturnCap(double reading, const NoReturnCap& cap);

}  // namespace sar_slam::core
