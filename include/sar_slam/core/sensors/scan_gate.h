// The checks every consumer of a scan stream makes before it uses a scan, in one place (the offline
// mapper and the dpslam node): a usable header (ValidateScan), the beam count of the first usable
// scan, at least one beam that says something, and strictly increasing stamps. NaN and +-inf
// ranges pass: what each beam means is REP-117's business (ClassifyRange), not a reason to drop a
// scan. A scan with no hit and no free space at all (every range NaN, -inf or below range_min: a
// blinded or failing laser) is dropped: it would only move the particles on odometry, and the
// next scan's odometry step covers that anyway.
#pragma once

#include "sar_slam/core/sensors/laser_scan.h"

#include <cstddef>
#include <cstdint>

namespace sar_slam::core {

enum class ScanVerdict : std::uint8_t {
  kAccepted = 0,
  kInvalidHeader,       ///< ValidateScan failed (increment, range limits, intensities)
  kBeamCountChanged,    ///< a different number of beams than the first usable scan
  kStampNotIncreasing,  ///< stamp equal to or older than the last scan marked used
  kNoUsableBeams,       ///< no beam is a hit or a no-return (BeamCounts::usable() == 0)
};

/// "accepted", "invalid_scan_header", "beam_count_changed", "stamp_not_increasing",
/// "no_usable_beams": the reasons the offline mapper's stats.json and the node's diagnostics count
/// drops under.
const char* ToString(ScanVerdict verdict);

class ScanGate {
 public:
  /// The verdict on `scan`. The first scan with a usable header fixes the beam count (it is kept
  /// even when the scan is dropped later for another reason, e.g. missing tf).
  ScanVerdict Check(const LaserScan& scan);
  /// Records that a scan with this stamp was used: later scans must be newer.
  void MarkUsed(double stamp) { last_stamp_ = stamp; used_ = true; }
  /// Forgets the beam count and the last stamp.
  void Reset() { *this = ScanGate(); }

  std::size_t beam_count() const { return beam_count_; }
  /// The stamp last marked used; 0 before the first.
  double last_stamp() const { return last_stamp_; }

 private:
  std::size_t beam_count_ = 0;
  double last_stamp_ = 0.0;
  bool used_ = false;
};

}  // namespace sar_slam::core
