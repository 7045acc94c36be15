// Reader of DP-SLAM logs (Eliazar & Parr, "DP-SLAM 2.0", ICRA 2004; the loop5 log of its release):
// alternating lines
//   Odometry x y theta          (m, m, rad; raw cumulative odometry of the base)
//   Laser n r0 .. r(n-1)        (m; 181 beams from -90 to +90 deg in the release)
// Beam angles follow the CARMEN convention (carmen_log.h: CarmenBeamGeometry), which gives 1 deg
// steps from -90 to +90 deg for n = 181. The laser is taken at the base origin (DP-SLAM models no
// mount offset). The log has no stamps: scan k (counting every Laser line, so a skipped line
// leaves a gap) gets first_stamp + k / rate_hz. A Laser line takes the Odometry line before it;
// a Laser line without one, or whose Odometry line was malformed, is skipped and counted.
// The no-return cap is found as for CARMEN logs (no_return_cap.h; loop5: 8.183 m).
#pragma once

#include "sar_slam/core/io/odometry_scan_log.h"

#include <iosfwd>
#include <optional>
#include <string>

namespace sar_slam::core {

struct DpSlamReadOptions {
  double rate_hz = 5.0;       ///< synthesized scan rate; the release does not state one
  double first_stamp = 1.0;   ///< stamp of the first scan, s (ROS treats time 0 as "unset")
  std::optional<double> max_range;  ///< overrides the detected no-return cap (m)
  CapDetectionOptions cap_detection;
  std::size_t max_beams = 100000;   ///< larger beam counts are rejected as corrupt

  /// "" when usable, else a sentence naming the field.
  std::string Validate() const;
};

/// Reads a whole DP-SLAM log; never throws on content (malformed lines are in `skipped`).
/// @throws std::invalid_argument if `options` does not validate.
OdometryScanLog ReadDpSlamLog(std::istream& in, const DpSlamReadOptions& options = {});

/// @throws DatasetIoError if the file cannot be opened; std::invalid_argument as ReadDpSlamLog.
OdometryScanLog ReadDpSlamLogFile(const std::string& path, const DpSlamReadOptions& options = {});

}  // namespace sar_slam::core
