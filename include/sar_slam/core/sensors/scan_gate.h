// The checks every consumer of a scan stream makes before it uses a scan, in one place (the offline
// mapper and the dpslam node): a usable header (ValidateScan), the beam count of the first usable
// scan, at least one beam that says something, and strictly increasing stamps. NaN and +-inf
// ranges pass: what each beam means is REP-117's business (ClassifyRange), not a reason to drop a
// scan. A scan with no hit and no free space at all (every range NaN, -inf or below range_min: a
// blinded or failing laser) is dropped: it would only move the particles on odometry, and the
// next scan's odometry step covers that anyway.
//
// The odometry at each scan is checked too (CheckOdometry): a step no robot drives between two
// scans is a jump of the odometry frame (a base driver restarted, a corrupt message), and mapping
// it would throw the map across the jump, or grow its grid by kilometres until memory runs out.
#pragma once

#include "sar_slam/core/geometry/pose2d.h"
#include "sar_slam/core/sensors/laser_scan.h"

#include <algorithm>
#include <cstddef>
#include <cstdint>

namespace sar_slam::core {

enum class ScanVerdict : std::uint8_t {
  kAccepted = 0,
  kInvalidHeader,       ///< ValidateScan failed (increment, range limits, intensities)
  kBeamCountChanged,    ///< a different number of beams than the first usable scan
  kStampNotIncreasing,  ///< stamp equal to or older than the last scan marked used
  kNoUsableBeams,       ///< no beam is a hit or a no-return (BeamCounts::usable() == 0)
  kOdometryJump,        ///< the odometry moved farther since the last scan used than a robot drives
};

/// "accepted", "invalid_scan_header", "beam_count_changed", "stamp_not_increasing",
/// "no_usable_beams", "odometry_jump": the reasons the offline mapper's stats.json and the node's
/// diagnostics count drops under.
const char* ToString(ScanVerdict verdict);

/// An odometry step between two scans used is a jump when it is longer than kMaxOdometryStep (m)
/// and than kMaxOdometrySpeed (m/s) times the time between them. Intel's keyframed log steps at
/// most 1.17 m, aces's 1.57 m (after a 38 s gap), malaga's 0.76 m; a rescue robot drives well
/// under 2 m/s. The step alone decides below the speed's share: a log's stamps can be jittery.
constexpr double kMaxOdometryStep = 5.0;
constexpr double kMaxOdometrySpeed = 5.0;
/// Whether an odometry step of `step` m over `seconds` is a jump by those limits (ScanGate and
/// bag_validate both judge with it).
inline bool IsOdometryJump(double step, double seconds) {
  return step > std::max(kMaxOdometryStep, kMaxOdometrySpeed * seconds);
}

class ScanGate {
 public:
  /// The verdict on `scan`. The first scan with a usable header fixes the beam count (it is kept
  /// even when the scan is dropped later for another reason, e.g. missing tf).
  ScanVerdict Check(const LaserScan& scan);
  /// The beams of the scan Check last counted by kind (CountBeams; empty for a scan refused before
  /// that), so a caller need not count them again.
  const BeamCounts& beam_counts() const { return beam_counts_; }
  /// The verdict on the odometry `measured` (odom -> base_link) at a scan of `stamp` that passed
  /// Check. *corrected receives the pose to map with: `measured` behind the correction that
  /// bridges the jumps so far (identity until the first). On a jump (kOdometryJump) the scan is to
  /// be dropped, and the correction changes so that the odometry goes on from the last scan used,
  /// as if the robot had stood still across the jump: the next scans map on, and the scan matcher
  /// takes up what the robot did move. A single bad message so costs two scans (the jump there
  /// and the jump back).
  ScanVerdict CheckOdometry(double stamp, const Pose2D& measured, Pose2D* corrected);
  /// Records that a scan with this stamp and (corrected) odometry was used: later scans must be
  /// newer, and their odometry steps are measured from it.
  void MarkUsed(double stamp, const Pose2D& corrected_odom) {
    last_stamp_ = stamp;
    last_odom_ = corrected_odom;
    used_ = true;
  }
  /// Forgets the beam count, the last stamp and odometry, and the correction.
  void Reset() { *this = ScanGate(); }

  std::size_t beam_count() const { return beam_count_; }
  /// The stamp last marked used; 0 before the first.
  double last_stamp() const { return last_stamp_; }
  /// measured odom -> corrected odom; identity until a jump.
  const Pose2D& odometry_correction() const { return correction_; }
  /// The length (m) of the last jump CheckOdometry found; 0 before any.
  double last_jump() const { return last_jump_; }

 private:
  std::size_t beam_count_ = 0;
  BeamCounts beam_counts_;
  double last_stamp_ = 0.0;
  Pose2D last_odom_;
  Pose2D correction_;
  double last_jump_ = 0.0;
  bool used_ = false;
};

}  // namespace sar_slam::core
