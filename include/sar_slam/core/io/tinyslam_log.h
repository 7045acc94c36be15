// Reader of tinySLAM .dat logs (Steux & El Hamzaoui, "tinySLAM: A SLAM algorithm in less than 200
// lines C-language program", ICARCV 2010; the exp1/exp3 lab runs). One scan a line, 707 fields:
//   t_us <ignored> q1 q2 <21 ignored fields> r1 .. r682
// t_us is the stamp in microseconds, q1/q2 the cumulative left/right wheel encoder ticks, r the
// Hokuyo URG ranges in millimetres from -120 to +120 deg (first beam at -120, last at +120).
// Odometry: each tick step is turned into wheel rotations (2 pi / ticks_per_revolution a tick) and
// integrated along the arc by the differential-drive model (odometry/diff_drive.h), starting at the
// origin at the first good line. Ranges: 0 is "no return" (+inf); 1..19 mm are URG error codes
// (URG-04LX communication specification, SCIP 2.0: distances below 20 mm report errors), written
// as NaN (REP-117: erroneous reading).
#pragma once

#include "sar_slam/core/io/odometry_scan_log.h"
#include "sar_slam/core/odometry/diff_drive.h"

#include <iosfwd>
#include <string>

namespace sar_slam::core {

/// The robot and sensor of the tinySLAM lab runs (defaults from the tinySLAM release).
struct TinySlamOptions {
  double ticks_per_revolution = 2000.0;
  double wheel_radius = 0.077;  ///< m, both wheels
  double axle_length = 0.33;    ///< m, between the wheels (the data gives the half axle, 0.165)
  double laser_x = 0.145;       ///< m, laser ahead of the axle centre
  std::size_t beams = 682;
  double first_beam_deg = -120.0;
  double last_beam_deg = 120.0;
  double range_min = 0.02;      ///< m, URG-04LX
  double range_max = 5.6;       ///< m, URG-04LX

  /// "" when usable, else a sentence naming the field.
  std::string Validate() const;
  DiffDriveParams Drive() const { return {wheel_radius, wheel_radius, axle_length}; }
};

/// Reads a whole tinySLAM log; never throws on content (malformed lines are in `skipped`).
/// @throws std::invalid_argument if `options` does not validate.
OdometryScanLog ReadTinySlamLog(std::istream& in, const TinySlamOptions& options = {});

/// @throws DatasetIoError if the file cannot be opened; std::invalid_argument as ReadTinySlamLog.
OdometryScanLog ReadTinySlamLogFile(const std::string& path, const TinySlamOptions& options = {});

}  // namespace sar_slam::core
