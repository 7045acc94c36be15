#include "sar_slam/core/sensors/scan_gate.h"

namespace sar_slam::core {

const char* ToString(ScanVerdict verdict) {
  switch (verdict) {
    case ScanVerdict::kAccepted: return "accepted";
    case ScanVerdict::kInvalidHeader: return "invalid_scan_header";
    case ScanVerdict::kBeamCountChanged: return "beam_count_changed";
    case ScanVerdict::kStampNotIncreasing: return "stamp_not_increasing";
    case ScanVerdict::kNoUsableBeams: return "no_usable_beams";
  }
  return "unknown";
}

ScanVerdict ScanGate::Check(const LaserScan& scan) {
  if (!ValidateScan(scan).empty()) return ScanVerdict::kInvalidHeader;
  if (beam_count_ == 0) beam_count_ = scan.ranges.size();
  if (scan.ranges.size() != beam_count_) return ScanVerdict::kBeamCountChanged;
  if (CountBeams(scan).usable() == 0) return ScanVerdict::kNoUsableBeams;
  if (used_ && scan.stamp <= last_stamp_) return ScanVerdict::kStampNotIncreasing;
  return ScanVerdict::kAccepted;
}

}  // namespace sar_slam::core
