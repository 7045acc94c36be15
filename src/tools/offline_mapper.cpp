// offline_mapper: maps a bag without a roscore. See include/sar_slam/ros/offline_mapper.h.
#include "sar_slam/core/io/text_fields.h"
#include "sar_slam/core/mapping/pipeline_factory.h"
#include "sar_slam/ros/offline_mapper.h"

#include <ros/time.h>

#include <cstdint>
#include <cstdio>
#include <iostream>
#include <limits>
#include <string>

namespace {

const char kUsage[] =
    "usage: offline_mapper --bag BAG --pipeline NAME --out DIR [--config YAML] [--seed N]\n"
    "                      [--scan-topic TOPIC] [--odom-frame F] [--base-frame F] [--no-progress]\n"
    "       offline_mapper --describe NAME   (print a pipeline's options and defaults)\n";

}  // namespace

int main(int argc, char** argv) {
  ros::Time::init();  // rosbag and tf2 use ros::Time; no roscore is contacted
  sar_slam::ros_bridge::OfflineMapperOptions options;
  options.progress = true;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool has_value = i + 1 < argc;
    auto value = [&](const char*) -> std::string { return has_value ? argv[++i] : ""; };
    if (!has_value && arg.rfind("--", 0) == 0 && arg != "--no-progress" && arg != "--help") {
      std::cerr << "offline_mapper: " << arg << " needs a value\n" << kUsage;
      return 2;
    }
    if (arg == "--bag") {
      options.bag = value("--bag");
    } else if (arg == "--pipeline") {
      options.pipeline = value("--pipeline");
    } else if (arg == "--out") {
      options.out_dir = value("--out");
    } else if (arg == "--config") {
      options.config = value("--config");
    } else if (arg == "--seed") {
      const std::string text = value("--seed");
      if (!sar_slam::core::ParseCountArgument(text, 0, std::numeric_limits<std::uint64_t>::max(), &options.seed)) {
        std::cerr << "offline_mapper: --seed must be a non-negative integer (got '" << text << "')\n";
        return 2;
      }
    } else if (arg == "--scan-topic") {
      options.scan_topic = value("--scan-topic");
    } else if (arg == "--odom-frame") {
      options.odom_frame = value("--odom-frame");
    } else if (arg == "--base-frame") {
      options.base_frame = value("--base-frame");
    } else if (arg == "--no-progress") {
      options.progress = false;
    } else if (arg == "--describe") {
      const std::string name = value("--describe");
      const std::string text = sar_slam::core::DescribePipelineOptions(name);
      if (text.empty()) {
        std::cerr << "offline_mapper: unknown pipeline '" << name << "'\n";
        return 2;
      }
      std::cout << text;
      return 0;
    } else if (arg == "-h" || arg == "--help") {
      std::cout << kUsage;
      return 0;
    } else {
      std::cerr << "offline_mapper: unknown argument '" << arg << "'\n" << kUsage;
      return 2;
    }
  }
  if (options.bag.empty() || options.out_dir.empty()) {
    std::cerr << "offline_mapper: --bag and --out are required\n" << kUsage;
    return 2;
  }

  const auto result = sar_slam::ros_bridge::RunOfflineMapper(options);
  if (!result.ok()) {
    std::cerr << "offline_mapper: " << result.error() << "\n";
    return 1;
  }
  const auto& r = result.value();
  std::printf("offline_mapper: %s pipeline, %zu of %zu scans used", options.pipeline.c_str(), r.scans_used,
              r.scans_read);
  for (const auto& [reason, count] : r.dropped) std::printf(", %zu dropped (%s)", count, reason.c_str());
  std::printf("\noffline_mapper: %.2f s wall, %.2f s CPU, %.1f MB peak, map agreement %.4f; outputs in %s\n",
              r.wall_seconds, r.cpu_seconds, r.peak_memory_mb, r.map_agreement, options.out_dir.c_str());
  if (!r.removed_stale.empty()) {
    std::printf("offline_mapper: removed an earlier run's outputs this run does not write:");
    for (const std::string& name : r.removed_stale) std::printf(" %s", name.c_str());
    std::printf("\n");
  }
  return 0;
}
