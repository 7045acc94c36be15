// offline_mapper: maps a recorded bag directly (no roscore) with a chosen pipeline, as fast as the
// CPU allows, and writes the output folder every pipeline shares:
//   map.pgm + map.yaml   map_server format (trinary)
//   trajectory.tum       the final estimate of the base_link pose at every scan used
//   ground_truth.tum     the bag's /ground_truth/odom (nav_msgs/Odometry), when it has any, to score
//                        trajectory.tum with evaluate_trajectory (malformed poses are skipped and counted)
//   stats.json           wall and CPU seconds, peak memory, scans used and dropped by reason, map agreement
//   map.png              the map with the trajectory drawn
//   submaps.json, submaps/NNN.pgm+yaml   the dpslam pipeline's sub-maps (core/dpslam/submap_io.h)
#pragma once

#include "sar_slam/core/common/status.h"
#include "sar_slam/core/dpslam/prior_floor_estimate.h"
#include "sar_slam/core/eval/loop_check.h"

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace sar_slam::ros_bridge {

struct OfflineMapperOptions {
  std::string bag;
  std::string pipeline = "odometry";
  std::string out_dir;
  std::string config;  ///< optional YAML with the pipeline's options; "" = defaults
  std::uint64_t seed = 0;
  std::string scan_topic;   ///< "" = node_constants' /scan
  std::string odom_frame;   ///< "" = odom
  std::string base_frame;   ///< "" = base_link
  bool progress = false;    ///< draw a progress bar on stderr
};

struct OfflineMapperReport {
  std::size_t scans_read = 0;
  std::size_t scans_used = 0;
  std::map<std::string, std::size_t> dropped;  ///< reason -> count
  std::size_t tf_messages = 0;
  std::size_t tf_rejected = 0;  ///< transforms tf2 refused (bad stamps, empty frames)
  double wall_seconds = 0.0;
  double cpu_seconds = 0.0;
  double peak_memory_mb = 0.0;
  double map_agreement = 0.0;   ///< see core/eval/map_agreement.h
  std::size_t agreement_endpoints = 0;
  double bag_seconds = 0.0;     ///< recorded duration of the scans used
  // What only some pipelines have is empty for the others, and stats.json says null there.
  std::optional<std::size_t> submaps;      ///< sub-maps written (dpslam pipeline, flat or hierarchical)
  std::optional<std::size_t> resamplings;  ///< the particle filter's resampling steps (the high level's
                                           ///< for the hierarchical variant)
  // The flat DP-SLAM filter's alone:
  std::optional<std::size_t> shared_insertions;  ///< particle insertions copies of one particle made once
  std::optional<std::size_t> shared_proposals;   ///< particle proposals and weights copies of one particle made once
  std::optional<std::size_t> wide_climbs;        ///< proposals that climbed the wide field too (matcher.wide_gate)
  /// The motion prior's floor at the end of the run: estimated from the data with
  /// matcher.prior_floor_adaptive.
  std::optional<core::PriorFloor> prior_floor;
  /// The odometry's distance scale at the end of the run (1 unless odometry_scale.enabled).
  std::optional<double> odometry_scale;
  std::size_t ground_truth_poses = 0;    ///< poses written to ground_truth.tum (0: none, no file)
  std::size_t ground_truth_skipped = 0;  ///< /ground_truth/odom messages with a malformed pose or stamp
  /// Outputs of an earlier run in the same folder that this run does not write again (its
  /// ground_truth.tum, submaps.json, sub-map grids), removed so the folder holds one run.
  std::vector<std::string> removed_stale;
};

/// Runs the whole job. @return the report, or the reason nothing could be written (unreadable bag,
/// bad config, unknown pipeline, no usable scan, output folder not writable).
/// @param used_scans  if not null, receives the scans used with their mounts, one per trajectory
///                    pose (for checks that place them again, such as loop_check).
core::Result<OfflineMapperReport> RunOfflineMapper(const OfflineMapperOptions& options,
                                                   std::vector<core::MountedScan>* used_scans = nullptr);

}  // namespace sar_slam::ros_bridge
