// dpslam_scaling: DP-SLAM's shared ancestry grid against a map copy per particle, on the first scans
// of a bag, for several particle counts. See core/eval/dpslam_scaling.h and bench/dpslam_scaling.sh.
#include "sar_slam/core/common/params.h"
#include "sar_slam/core/eval/dpslam_scaling.h"
#include "sar_slam/core/io/text_fields.h"
#include "sar_slam/ros/bag_scan_reader.h"

#include <ros/time.h>

#include <cstdint>
#include <cstdio>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace {

const char kUsage[] =
    "usage: dpslam_scaling --bag BAG [--scans N] [--particles P1,P2,...] [--config YAML] [--seed N]\n"
    "                      [--scan-topic TOPIC] [--odom-frame F] [--base-frame F]\n"
    "  runs the dpslam filter over the first N usable scans (default 200) with each map store\n"
    "  (ancestry, map_copy) for each particle count (default 10,30,100,300); options from the\n"
    "  config's dpslam section (default: the filter's defaults), its particle count replaced.\n";

}  // namespace

int main(int argc, char** argv) {
  ros::Time::init();  // rosbag and tf2 use ros::Time; no roscore is contacted
  namespace core = sar_slam::core;
  sar_slam::ros_bridge::BagScanOptions bag_options;
  std::uint64_t scans = 200, seed = 0;
  std::vector<int> particle_counts = {10, 30, 100, 300};
  std::string config;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-h" || arg == "--help") {
      std::cout << kUsage;
      return 0;
    }
    if (i + 1 >= argc) {
      std::cerr << "dpslam_scaling: " << arg << (arg.rfind("--", 0) == 0 ? " needs a value\n" : " is not an option\n")
                << kUsage;
      return 2;
    }
    const std::string value = argv[++i];
    if (arg == "--bag") {
      bag_options.bag = value;
    } else if (arg == "--scan-topic") {
      bag_options.scan_topic = value;
    } else if (arg == "--odom-frame") {
      bag_options.odom_frame = value;
    } else if (arg == "--base-frame") {
      bag_options.base_frame = value;
    } else if (arg == "--config") {
      config = value;
    } else if (arg == "--scans" || arg == "--seed") {
      std::uint64_t v = 0;
      if (!core::ParseCountArgument(value, arg == "--scans" ? 1 : 0, std::numeric_limits<std::uint64_t>::max(), &v)) {
        std::cerr << "dpslam_scaling: " << arg << " must be a " << (arg == "--scans" ? "positive" : "non-negative")
                  << " integer (got '" << value << "')\n";
        return 2;
      }
      (arg == "--scans" ? scans : seed) = v;
    } else if (arg == "--particles") {
      particle_counts.clear();
      std::stringstream list(value);
      std::string item;
      while (std::getline(list, item, ',')) {
        std::uint64_t p = 0;
        if (!core::ParseCountArgument(item, 1, 100000, &p)) {
          std::cerr << "dpslam_scaling: --particles takes a comma-separated list of counts 1..100000 (got '"
                    << value << "')\n";
          return 2;
        }
        particle_counts.push_back(static_cast<int>(p));
      }
    } else {
      std::cerr << "dpslam_scaling: unknown argument '" << arg << "'\n" << kUsage;
      return 2;
    }
  }
  if (bag_options.bag.empty() || particle_counts.empty()) {
    std::cerr << "dpslam_scaling: --bag is required\n" << kUsage;
    return 2;
  }

  const core::Result<core::ParamMap> params = core::LoadParamFileIfGiven(config);
  if (!params.ok()) {
    std::cerr << "dpslam_scaling: " << params.status().message() << "\n";
    return 1;
  }
  const core::Result<core::DpSlamOptions> options = core::LoadOptions<core::DpSlamOptions>(params.value(), "dpslam");
  if (!options.ok()) {
    std::cerr << "dpslam_scaling: " << options.status().message() << "\n";
    return 1;
  }

  sar_slam::ros_bridge::BagScanReader reader;
  std::vector<core::ScanInput> inputs;
  core::Status status = reader.Open(bag_options);
  if (status.ok()) {
    status = reader.ForEach(
        [&inputs](core::ScanInput& input) {
          inputs.push_back(std::move(input));
          return true;
        },
        scans);
  }
  if (!status.ok()) {
    std::cerr << "dpslam_scaling: " << status.message() << "\n";
    return 1;
  }
  std::printf("dpslam_scaling: %zu scans used of %zu read from %s", inputs.size(), reader.counts().scans_read,
              bag_options.bag.c_str());
  for (const auto& [reason, count] : reader.counts().dropped) std::printf(", %zu dropped (%s)", count, reason.c_str());
  std::printf("; seed %llu\n%s\n", static_cast<unsigned long long>(seed), core::ScalingTableHeader().c_str());
  std::fflush(stdout);

  bool all_identical = true;
  for (const int p : particle_counts) {
    // Interleaved per particle count, so load from other processes hits both stores alike.
    const core::ScalingRun shared =
        core::MeasureScaling(core::MapStore::kAncestryGrid, p, options.value(), seed, inputs);
    std::printf("%s\n", core::FormatScalingRow(shared).c_str());
    std::fflush(stdout);
    const core::ScalingRun copies = core::MeasureScaling(core::MapStore::kMapCopy, p, options.value(), seed, inputs);
    std::printf("%s\n", core::FormatScalingRow(copies).c_str());
    const bool identical = core::IdenticalTrajectories(shared.trajectory, copies.trajectory);
    all_identical = all_identical && identical;
    if (!identical) std::printf("  (the two stores' trajectories differ at %d particles)\n", p);
    std::fflush(stdout);
  }
  std::printf("trajectories identical across stores: %s\n", all_identical ? "yes" : "NO");
  return all_identical ? 0 : 3;
}
