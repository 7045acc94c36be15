// Maps a laser's own clock (SCIP's 24-bit millisecond counter) onto host time.
//
// The offset comes from TM1 round trips (Cristian 1989, "Probabilistic clock synchronization"):
// for a query sent at host time s that returns at r carrying sensor time c, the sensor read its
// clock at some host time in [s, r], best guessed as the midpoint, so offset = (s + r) / 2 - c with
// an error of at most (r - s) / 2 when the link delay is the same both ways. Of several round trips
// the shortest is kept: queueing and scheduling jitter only ever lengthen a round trip. The sensor
// stamps a scan with the time of its first step, so host time = sensor time + offset is the scan's
// acquisition time with the transmission latency already taken out, however long the scan then
// spends on the wire.
//
// The counter wraps every 2^24 ms (4.66 h); stamps are unwrapped against the previous one, so a
// scan is never dated 4.66 h back.
#pragma once

#include <cstdint>
#include <optional>

namespace sar_slam::core::drivers {

class SensorClock {
 public:
  /// Adds one TM1 round trip: host times of the query sent and the answer received (s), and the
  /// sensor time it carried (ms). A sample with received < sent is ignored.
  void AddSample(double sent, double received, std::uint32_t sensor_ms);
  /// Whether a sample has been taken since construction or Reset.
  bool calibrated() const { return best_round_trip_.has_value(); }
  /// The host time of a sensor time stamp, s; requires calibrated(). Each call unwraps against
  /// the stamp of the previous call (or of the best sample, for the first).
  double HostTime(std::uint32_t sensor_ms);
  /// Host time minus sensor time, s (valid when calibrated).
  double offset() const { return offset_; }
  /// The shortest round trip seen, s (0 before any sample).
  double best_round_trip() const { return best_round_trip_.value_or(0.0); }
  /// Forgets the calibration (after a reconnect the sensor may have been power-cycled).
  void Reset();

 private:
  double offset_ = 0.0;
  std::optional<double> best_round_trip_;
  std::int64_t last_unwrapped_ms_ = 0;  ///< the previous stamp, unwrapped
  std::uint32_t last_raw_ms_ = 0;
};

}  // namespace sar_slam::core::drivers
