// The common result of the dataset readers that pair each scan with the odometry pose at its
// stamp (DP-SLAM logs, tinySLAM .dat files): what dataset_to_bag writes into a bag.
#pragma once

#include "sar_slam/core/geometry/pose2d.h"
#include "sar_slam/core/io/line_issues.h"
#include "sar_slam/core/io/no_return_cap.h"
#include "sar_slam/core/sensors/laser_scan.h"

#include <cstddef>
#include <stdexcept>
#include <vector>

namespace sar_slam::core {

/// A dataset file that cannot be opened or read (content problems are LineIssues instead).
class DatasetIoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One scan and the odometry pose of the robot base at its stamp.
struct OdometryScan {
  std::size_t line = 0;  ///< 1-based line number of the scan in the file
  double stamp = 0.0;    ///< seconds (synthesized for DP-SLAM logs, which have none)
  Pose2D odometry;       ///< base pose in the odometry frame
  LaserScan scan;        ///< ranges in metres, no-returns +inf, erroneous readings NaN (REP-117)
};

struct OdometryScanLog {
  std::vector<OdometryScan> scans;  ///< in file order
  /// Pose of the laser on the base (base_link -> base_laser), from the dataset's documentation.
  Pose2D laser_mount;
  std::size_t lines_read = 0;
  std::size_t blank_lines = 0;
  std::size_t odometry_lines = 0;  ///< well-formed odometry lines (DP-SLAM `Odometry`)
  LineIssues skipped;              ///< malformed lines, with line and reason
  NoReturnCap cap;                 ///< readings at or above it became +inf
  std::size_t no_return_beams = 0;
  std::size_t invalid_beams = 0;   ///< readings written as NaN (sensor error codes)
};

}  // namespace sar_slam::core
