#include "sar_slam/core/drivers/sensor_clock.h"

#include "sar_slam/core/drivers/scip.h"

namespace sar_slam::core::drivers {

void SensorClock::AddSample(double sent, double received, std::uint32_t sensor_ms) {
  const double round_trip = received - sent;
  if (round_trip < 0.0) return;
  if (best_round_trip_ && round_trip >= *best_round_trip_) return;
  best_round_trip_ = round_trip;
  // The counter shows whole milliseconds, truncated: the true sensor time is half a millisecond
  // later on average.
  offset_ = (sent + received) / 2.0 - (sensor_ms + 0.5) / 1000.0;
  last_raw_ms_ = sensor_ms;
  last_unwrapped_ms_ = sensor_ms;
}

double SensorClock::HostTime(std::uint32_t sensor_ms) {
  // The step from the previous stamp, in (-2^23, 2^23] ms: forward across a wrap, or a little back.
  constexpr std::int64_t kModulus = scip::kTimestampModulus;
  std::int64_t delta = (static_cast<std::int64_t>(sensor_ms) - last_raw_ms_) % kModulus;
  if (delta < 0) delta += kModulus;
  if (delta > kModulus / 2) delta -= kModulus;
  last_unwrapped_ms_ += delta;
  last_raw_ms_ = sensor_ms;
  return offset_ + (static_cast<double>(last_unwrapped_ms_) + 0.5) / 1000.0;
}

void SensorClock::Reset() { *this = SensorClock(); }

}  // namespace sar_slam::core::drivers
