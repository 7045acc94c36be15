// Reader of CARMEN log files (the Radish / Freiburg datasets), ROS-free.
//
// Message layouts read (CARMEN logger, `carmen/logger/writelog.c`; the old format without the
// trailing `host logger_timestamp` is accepted too):
//   ODOM x y theta tv rv accel timestamp host logger_timestamp
//   TRUEPOS true_x true_y true_theta odom_x odom_y odom_theta timestamp host logger_timestamp
//   FLASER|RLASER n r1..rn x y theta odom_x odom_y odom_theta timestamp host logger_timestamp
//   RAWLASER1..4 laser_type start_angle fov resolution max_range accuracy remission_mode
//                n r1..rn m e1..em timestamp host logger_timestamp
//   ROBOTLASER1|ROBOTLASER2 laser_type start_angle fov resolution max_range accuracy remission_mode
//               n r1..rn m e1..em laser_x laser_y laser_theta robot_x robot_y robot_theta
//               tv rv forward_safety_dist side_safety_dist turn_axis timestamp host logger_timestamp
//   PARAM name value [host logger_timestamp]
// Any other message (NEFF, SYNC, GPSNMEA, ...) is counted as an unused type, not an error.
//
// FLASER/RLASER carry no angles. Beam i of n points at -90 deg + i * step, with step = 180/(n-1) deg
// for odd n (181, 361: the last beam at +90 deg) and 180/n deg for even n (180, 360: the last beam
// at 90 deg - step), the convention of the SICK LMS scans these logs hold. RAWLASER and ROBOTLASER1
// give start_angle and resolution themselves.
//
// Readings at or above the log's no-return cap become +inf (REP-117); see no_return_cap.h for how
// the cap is found. RAWLASER/ROBOTLASER1 lines state their own max_range, which is their cap unless
// the user overrides it.
//
// A malformed line is reported with its number and reason and skipped; the reader never throws on
// content. Stamps are returned as written: the caller decides what to do with zero, repeated or
// backwards stamps (carmen_to_bag drops them and counts them).
#pragma once

#include "sar_slam/core/geometry/pose2d.h"
#include "sar_slam/core/io/line_issues.h"
#include "sar_slam/core/io/no_return_cap.h"
#include "sar_slam/core/sensors/laser_scan.h"

#include <cstddef>
#include <iosfwd>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace sar_slam::core {

/// A CARMEN log that cannot be opened or read (not a content problem: those are LineIssues).
class CarmenIoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// angle_min and angle_increment (radians) of beams 0..n-1 of a FLASER/RLASER line, per the
/// convention above. @throws std::invalid_argument if n == 0.
struct BeamGeometry {
  double angle_min = 0.0;
  double angle_increment = 0.0;
};
BeamGeometry CarmenBeamGeometry(std::size_t n);

/// The laser messages, in CARMEN's names.
enum class CarmenLaserType { kFlaser, kRlaser, kRawLaser, kRobotLaser };

/// One laser line.
struct CarmenLaser {
  CarmenLaserType type = CarmenLaserType::kFlaser;
  std::string type_name;  ///< as written: "FLASER", "RLASER", "RAWLASER3", "ROBOTLASER1", ...
  /// Which laser: 1 front (FLASER, RAWLASER1, ROBOTLASER1), 2 rear (RLASER, RAWLASER2, ROBOTLASER2),
  /// 3, 4 (RAWLASER3, RAWLASER4).
  int laser_number = 1;
  std::size_t line = 0;  ///< 1-based line number
  double stamp = 0.0;    ///< the sensor timestamp field, seconds
  /// Ranges in metres with no-returns as +inf; angles per the convention; stamp = `stamp`;
  /// range_min 0; range_max = the cap when one is active, else the largest reading of the log (or
  /// the line's max_range field). frame_id is left empty for the caller.
  LaserScan scan;
  /// FLASER, RLASER and ROBOTLASER1 carry the laser's pose and the robot's odometry pose;
  /// RAWLASER carries neither.
  bool has_poses = false;
  Pose2D laser_pose;  ///< x y theta (FLASER) or laser_x.. (ROBOTLASER1)
  Pose2D odometry;    ///< odom_x.. (FLASER) or robot_x.. (ROBOTLASER1)
  double max_range_field = 0.0;  ///< RAWLASER/ROBOTLASER1 max_range field; 0 for FLASER/RLASER
  std::size_t no_return_beams = 0;  ///< readings turned into +inf by the cap
};

/// One ODOM line.
struct CarmenOdometry {
  std::size_t line = 0;
  double stamp = 0.0;
  Pose2D pose;
  double translational_velocity = 0.0;  ///< tv, m/s
  double rotational_velocity = 0.0;     ///< rv, rad/s
};

/// One TRUEPOS line (simulator ground truth).
struct CarmenTruePose {
  std::size_t line = 0;
  double stamp = 0.0;
  Pose2D true_pose;
  Pose2D odometry;
};

/// One PARAM line; the value is kept as text ("0.78", "on").
struct CarmenParam {
  std::size_t line = 0;
  std::string name;
  std::string value;
};

/// What a read found, for the summary a converter prints.
struct CarmenSummary {
  std::size_t lines_read = 0;
  std::size_t comment_lines = 0;  ///< lines starting with '#'
  std::size_t blank_lines = 0;
  std::map<std::string, std::size_t> records;       ///< well-formed lines per message name
  std::map<std::string, std::size_t> unused_types;  ///< NEFF, SYNC, ...: counted, not errors
  LineIssues skipped;                               ///< malformed lines, with line and reason
  NoReturnCap cap;                                  ///< the cap of the FLASER/RLASER lines
  std::size_t no_return_beams = 0;                  ///< readings turned into +inf, all lasers
  std::size_t largest_reading_count = 0;            ///< how often the largest reading occurred
  double largest_reading = 0.0;                     ///< the largest finite reading of all lasers
};

struct CarmenLog {
  std::vector<CarmenLaser> lasers;  ///< in file order
  std::vector<CarmenOdometry> odometry;
  std::vector<CarmenTruePose> true_poses;
  std::vector<CarmenParam> params;
  CarmenSummary summary;

  /// The value of the last PARAM line named `name`, or nullopt.
  std::optional<std::string> Param(const std::string& name) const;
  /// The last PARAM `name` read as a finite number; nullopt when absent.
  /// @throws std::invalid_argument if present but not a number (the message names the line).
  std::optional<double> NumericParam(const std::string& name) const;
};

struct CarmenReadOptions {
  /// Readings at or above this (m) are no-returns; overrides detection (--max-range).
  std::optional<double> max_range;
  CapDetectionOptions cap_detection;
  /// Lines declaring more beams than this are rejected (kBadCount), so a corrupt count cannot make
  /// the reader reserve gigabytes.
  std::size_t max_beams = 100000;
};

/// Reads a whole log. Never throws on content: malformed lines end up in summary.skipped.
/// @throws std::invalid_argument if options.max_range is given and not finite and positive, or
///         options.cap_detection does not validate.
CarmenLog ReadCarmenLog(std::istream& in, const CarmenReadOptions& options = {});

/// ReadCarmenLog on a file. @throws CarmenIoError if the file cannot be opened.
CarmenLog ReadCarmenLogFile(const std::string& path, const CarmenReadOptions& options = {});

}  // namespace sar_slam::core
