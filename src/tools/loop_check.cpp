// loop_check --bag BAG --out DIR [--pipeline NAME] [--config YAML] [--seed N] [--last N]
//            [--max-range M] [--scan-topic T] [--odom-frame F] [--base-frame F]
// Maps the bag with offline_mapper's pipeline (writing its output folder), then measures how well the
// FINAL trajectory closes the loop (core/eval/loop_check.h): the last N scans' endpoints against the
// map of the first half of the log. Writes DIR/loop_check.png (first-half map, trajectory, measured
// endpoints in orange); the last line is `RESULT mean_endpoint_distance=<m> scans=<n> endpoints=<n>`.
#include "sar_slam/core/eval/loop_check.h"
#include "sar_slam/core/io/text_fields.h"
#include "sar_slam/core/io/tum.h"
#include "sar_slam/ros/offline_mapper.h"

#include <ros/time.h>

#include <cstdint>
#include <iostream>
#include <limits>
#include <string>

namespace {

const char kUsage[] =
    "usage: loop_check --bag BAG --out DIR [--pipeline NAME (dpslam)] [--config YAML] [--seed N] [--last N (20)]\n"
    "                  [--max-range M (15)] [--scan-topic TOPIC] [--odom-frame F] [--base-frame F]\n"
    "--config configures the mapping pipeline. The first-half map is a 0.05 m log-odds grid with the\n"
    "defaults of core/grid/grid_options.h, using hits up to --max-range metres (0 = the scan's range_max).\n";

}  // namespace

int main(int argc, char** argv) {
  ros::Time::init();  // rosbag and tf2 use ros::Time; no roscore is contacted
  namespace core = sar_slam::core;
  sar_slam::ros_bridge::OfflineMapperOptions options;
  options.pipeline = "dpslam";
  core::LoopCheckOptions check;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-h" || arg == "--help") {
      std::cout << kUsage;
      return 0;
    }
    if (i + 1 >= argc) {
      std::cerr << "loop_check: " << arg << " needs a value\n" << kUsage;
      return 2;
    }
    const std::string value = argv[++i];
    std::uint64_t number = 0;
    if (arg == "--bag") {
      options.bag = value;
    } else if (arg == "--out") {
      options.out_dir = value;
    } else if (arg == "--pipeline") {
      options.pipeline = value;
    } else if (arg == "--config") {
      options.config = value;
    } else if (arg == "--scan-topic") {
      options.scan_topic = value;
    } else if (arg == "--odom-frame") {
      options.odom_frame = value;
    } else if (arg == "--base-frame") {
      options.base_frame = value;
    } else if (arg == "--max-range") {
      if (!core::ParseRealArgument(value, 0.0, 1000.0, &check.grid.max_usable_range)) {
        std::cerr << "loop_check: --max-range must be a number of metres in [0, 1000] (got '" << value << "')\n";
        return 2;
      }
    } else if (arg == "--seed" || arg == "--last") {
      const bool last = arg == "--last";
      if (!core::ParseCountArgument(value, last ? 1 : 0, last ? 100000 : std::numeric_limits<std::uint64_t>::max(),
                                    &number)) {
        std::cerr << "loop_check: " << arg << " must be "
                  << (last ? "an integer in [1, 100000]" : "a non-negative integer") << " (got '" << value << "')\n";
        return 2;
      }
      if (arg == "--seed") options.seed = number;
      else check.last_scans = static_cast<int>(number);
    } else {
      std::cerr << "loop_check: unknown argument '" << arg << "'\n" << kUsage;
      return 2;
    }
  }
  if (options.bag.empty() || options.out_dir.empty()) {
    std::cerr << "loop_check: --bag and --out are required\n" << kUsage;
    return 2;
  }
  std::vector<core::MountedScan> scans;
  const auto mapped = sar_slam::ros_bridge::RunOfflineMapper(options, &scans);
  if (!mapped.ok()) {
    std::cerr << "loop_check: " << mapped.error() << "\n";
    return 1;
  }
  // The final estimate, as offline_mapper wrote it: one pose per scan used, in order.
  core::TumReadResult trajectory;
  try {
    trajectory = core::ReadTumFile(options.out_dir + "/trajectory.tum");
  } catch (const core::TumIoError& e) {
    std::cerr << "loop_check: " << e.what() << "\n";
    return 1;
  }
  const core::Result<core::LoopCheckResult> result = core::CheckLoopClosure(scans, trajectory.poses, check);
  if (!result.ok()) {
    std::cerr << "loop_check: " << result.error() << "\n";
    return 1;
  }
  try {
    core::WriteLoopCheckPng(options.out_dir + "/loop_check.png", result.value(), trajectory.poses);
  } catch (const std::runtime_error& e) {
    std::cerr << "loop_check: " << e.what() << "\n";
    return 1;
  }
  std::cout << "loop_check: " << options.pipeline << " pipeline on " << mapped.value().scans_used << " scans, "
            << mapped.value().wall_seconds << " s wall; outputs in " << options.out_dir << "\n"
            << core::FormatLoopCheck(result.value());
  return 0;
}
