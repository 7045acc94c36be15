#include "sar_slam/core/sensors/scan_gate.h"

namespace sar_slam::core {

const char* ToString(ScanVerdict verdict) {
  switch (verdict) {
    case ScanVerdict::kAccepted: return "accepted";
    case ScanVerdict::kInvalidHeader: return "invalid_scan_header";
    case ScanVerdict::kBeamCountChanged: return "beam_count_changed";
    case ScanVerdict::kStampNotIncreasing: return "stamp_not_increasing";
    case ScanVerdict::kNoUsableBeams: return "no_usable_beams";
    case ScanVerdict::kOdometryJump: return "odometry_jump";
  }
  return "unknown";
}

ScanVerdict ScanGate::Check(const LaserScan& scan) {
  beam_counts_ = BeamCounts();
  if (!ValidateScan(scan).empty()) return ScanVerdict::kInvalidHeader;
  if (beam_count_ == 0) beam_count_ = scan.ranges.size();
  if (scan.ranges.size() != beam_count_) return ScanVerdict::kBeamCountChanged;
  beam_counts_ = CountBeams(scan);
  if (beam_counts_.usable() == 0) return ScanVerdict::kNoUsableBeams;
  if (used_ && scan.stamp <= last_stamp_) return ScanVerdict::kStampNotIncreasing;
  return ScanVerdict::kAccepted;
}

ScanVerdict ScanGate::CheckOdometry(double stamp, const Pose2D& measured, Pose2D* corrected) {
  *corrected = correction_ * measured;
  if (!used_) return ScanVerdict::kAccepted;
  const double step = (corrected->translation() - last_odom_.translation()).norm();
  if (!IsOdometryJump(step, stamp - last_stamp_)) return ScanVerdict::kAccepted;
  last_jump_ = step;
  correction_ = last_odom_ * measured.inverse();
  *corrected = last_odom_;
  return ScanVerdict::kOdometryJump;
}

}  // namespace sar_slam::core
