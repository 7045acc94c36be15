// Turns a dataset read by the core readers (core/io) into bag messages through BagWriter: the
// policy of carmen_to_bag and dataset_to_bag, kept out of their mains so tests can run it.
//
// CARMEN policy (issue 2, ../shared/datasets/README.md):
// - Laser 1 (FLASER, RAWLASER1, ROBOTLASER1) goes to the scan topic in laser_frame; laser 2
//   (RLASER, RAWLASER2) to `rear_scan_topic` in `rear_laser_frame`. Lasers 3 and 4 have no mount in
//   CARMEN's parameters and are skipped and counted.
// - Mounts: PARAM robot_frontlaser_offset gives base_link -> base_laser = (offset, 0, 0); PARAM
//   robot_rearlaser_offset gives the rear laser at (-offset, 0, pi), as CARMEN's localize module
//   places it. A missing PARAM means offset 0 (CARMEN's default), and the report says so.
// - Odometry: the laser lines' own odometry fields, at their stamps, whenever the log's lasers carry
//   them (FLASER, RLASER, ROBOTLASER1). Only when none does are ODOM lines used: a corrected log's
//   dense ODOM lines are a different, jumping trajectory. Zero-stamped, duplicate and backwards
//   ODOM lines are skipped and counted.
// - A scan whose stamp is zero, repeats, or goes backwards (intel has 4) is dropped together with
//   its odometry, and counted with its line number: the bag keeps monotonic stamps per topic, and
//   every scan in it has its odometry at exactly its stamp.
// - A scan whose beam count or angles differ from the first scan of its topic is dropped: a LaserScan
//   topic has one geometry.
// - TRUEPOS lines go to the ground-truth topic.
#pragma once

#include "sar_slam/core/io/carmen_log.h"
#include "sar_slam/core/io/odometry_scan_log.h"
#include "sar_slam/ros/bag_writer.h"

#include <cstddef>
#include <map>
#include <string>
#include <vector>

namespace sar_slam::ros_bridge {

struct CarmenConversionOptions {
  std::string rear_scan_topic = "/scan_rear";
  std::string rear_laser_frame = "base_laser_rear";
};

/// One record that was not written, for the report.
struct SkippedRecord {
  std::size_t line = 0;
  std::string reason;
};

/// What a conversion wrote and what it dropped, and why.
struct ConversionReport {
  std::size_t scans_written = 0;
  std::size_t odometry_written = 0;
  std::size_t ground_truth_written = 0;
  std::map<std::string, std::size_t> skipped_scans;         ///< reason -> count
  std::map<std::string, std::size_t> skipped_odometry;      ///< reason -> count
  std::map<std::string, std::size_t> skipped_ground_truth;  ///< reason -> count
  std::vector<SkippedRecord> skipped_scan_lines;            ///< every dropped scan, in file order
  std::string odometry_source;                              ///< "FLASER odom fields", "ODOM lines", ...
  std::vector<std::string> notes;                           ///< assumptions the reader should know
};

/// Writes `log` into `writer` (which must not have written anything yet, so the mounts can be
/// declared). @throws BagWriterError on a write failure; std::invalid_argument when a mount PARAM is
/// not a number (the message names its line).
ConversionReport ConvertCarmenLog(const core::CarmenLog& log, BagWriter& writer,
                                  const CarmenConversionOptions& options = {});

/// Writes the scans of a DP-SLAM or tinySLAM log with their odometry and the log's laser mount.
/// Same stamp and geometry policy as ConvertCarmenLog. @throws BagWriterError on a write failure.
ConversionReport ConvertOdometryScanLog(const core::OdometryScanLog& log, BagWriter& writer);

/// The lines a converter prints after writing: messages written per topic (from the writer), scans
/// written, skipped scans by reason with their lines (the first `max_listed`), skipped odometry and
/// ground truth by reason, the odometry source and the notes. Each line starts with two spaces.
std::string FormatConversionReport(const ConversionReport& report, const BagWriter& writer,
                                   std::size_t max_listed = 20);

}  // namespace sar_slam::ros_bridge
