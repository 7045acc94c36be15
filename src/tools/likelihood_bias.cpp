// likelihood_bias: is the dpslam filter's particle weight unbiased at the true pose? Weighs every
// scan of a bag at its exact pose (a TUM file: a simulation's ground truth) against maps built from
// those poses; see core/eval/likelihood_bias.h and bench/README.md.
#include "sar_slam/core/common/params.h"
#include "sar_slam/core/dpslam/dpslam_filter.h"
#include "sar_slam/core/eval/likelihood_bias.h"
#include "sar_slam/core/eval/trajectory_error.h"
#include "sar_slam/core/io/text_fields.h"
#include "sar_slam/core/io/tum.h"
#include "sar_slam/ros/bag_scan_reader.h"

#include <ros/time.h>

#include <cstdint>
#include <cstdio>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

namespace {

const char kUsage[] =
    "usage: likelihood_bias --bag BAG --poses TUM [--map past|leave_one_out|lag:N]... [--config YAML]\n"
    "                       [--scan-topic TOPIC] [--odom-frame F] [--base-frame F]\n"
    "  weighs every scan of BAG at its exact base pose (TUM: the pose at each scan's stamp, e.g. the\n"
    "  ground_truth.tum offline_mapper writes for a simulated bag) along its heading, against an\n"
    "  evidence map of the other scans at their exact poses: the scans before it (past, the default),\n"
    "  all others (leave_one_out) or those before it and N after it (lag:N); --map may be repeated.\n"
    "  The weight is the config's dpslam section (default: the filter's defaults). Prints the mean\n"
    "  slope of the weight per m, its curvature and the offset of its peak (negative: behind).\n";

}  // namespace

int main(int argc, char** argv) {
  ros::Time::init();  // rosbag and tf2 use ros::Time; no roscore is contacted
  namespace core = sar_slam::core;
  sar_slam::ros_bridge::BagScanOptions bag_options;
  std::string poses_path, config;
  std::vector<core::LikelihoodBiasOptions> runs;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-h" || arg == "--help") {
      std::cout << kUsage;
      return 0;
    }
    if (i + 1 >= argc) {
      std::cerr << "likelihood_bias: " << arg << (arg.rfind("--", 0) == 0 ? " needs a value\n" : " is not an option\n")
                << kUsage;
      return 2;
    }
    const std::string value = argv[++i];
    if (arg == "--bag") {
      bag_options.bag = value;
    } else if (arg == "--poses") {
      poses_path = value;
    } else if (arg == "--config") {
      config = value;
    } else if (arg == "--scan-topic") {
      bag_options.scan_topic = value;
    } else if (arg == "--odom-frame") {
      bag_options.odom_frame = value;
    } else if (arg == "--base-frame") {
      bag_options.base_frame = value;
    } else if (arg == "--map") {
      core::LikelihoodBiasOptions run;
      std::uint64_t lag = 0;
      if (value == "past") {
        run.map = core::BiasMap::kPast;
      } else if (value == "leave_one_out") {
        run.map = core::BiasMap::kLeaveOneOut;
      } else if (value.rfind("lag:", 0) == 0 && core::ParseCountArgument(value.substr(4), 1, 1000000, &lag)) {
        run.map = core::BiasMap::kLag;
        run.lag = lag;
      } else {
        std::cerr << "likelihood_bias: --map takes past, leave_one_out or lag:N with N a positive integer (got '"
                  << value << "')\n";
        return 2;
      }
      runs.push_back(run);
    } else {
      std::cerr << "likelihood_bias: unknown argument '" << arg << "'\n" << kUsage;
      return 2;
    }
  }
  if (bag_options.bag.empty() || poses_path.empty()) {
    std::cerr << "likelihood_bias: --bag and --poses are required\n" << kUsage;
    return 2;
  }
  if (runs.empty()) runs.emplace_back();

  const core::Result<core::ParamMap> params = core::LoadParamFileIfGiven(config);
  if (!params.ok()) {
    std::cerr << "likelihood_bias: " << params.status().message() << "\n";
    return 1;
  }
  const core::Result<core::DpSlamOptions> filter = core::LoadOptions<core::DpSlamOptions>(params.value(), "dpslam");
  if (!filter.ok()) {
    std::cerr << "likelihood_bias: " << filter.status().message() << "\n";
    return 1;
  }

  core::TumReadResult truth;
  try {
    truth = core::ReadTumFile(poses_path);
  } catch (const core::TumIoError& e) {
    std::cerr << "likelihood_bias: " << e.what() << "\n";
    return 1;
  }
  if (!truth.errors.empty()) {
    std::cerr << "likelihood_bias: " << poses_path << " line " << truth.errors.front().line << ": "
              << truth.errors.front().message << " (" << truth.errors.size() << " malformed lines)\n";
    return 1;
  }

  // The bag's scans, each matched to the exact pose with its stamp (within 1 ms).
  sar_slam::ros_bridge::BagScanReader reader;
  core::Trajectory2D stamps;
  std::vector<core::MountedScan> all_scans;
  core::Status status = reader.Open(bag_options);
  if (status.ok()) {
    status = reader.ForEach([&](core::ScanInput& input) {
      stamps.emplace_back(input.scan.stamp, input.odom_pose);
      all_scans.push_back({std::move(input.scan), input.laser_mount});
      return true;
    });
  }
  if (!status.ok()) {
    std::cerr << "likelihood_bias: " << status.message() << "\n";
    return 1;
  }
  const std::vector<core::MatchedPose> matched = core::MatchByStamp(stamps, truth.poses, 0.001);
  std::vector<core::MountedScan> scans;
  std::vector<core::Pose2D> poses;
  for (std::size_t i = 0, m = 0; i < stamps.size() && m < matched.size(); ++i) {
    if (matched[m].reference.stamp != stamps[i].stamp) continue;  // this scan has no exact pose
    scans.push_back(std::move(all_scans[i]));
    poses.push_back(matched[m].estimate.pose);
    ++m;
  }
  std::printf("likelihood_bias: %zu scans used of %zu read from %s, %zu with an exact pose in %s\n",
              reader.counts().scans_used, reader.counts().scans_read, bag_options.bag.c_str(), scans.size(),
              poses_path.c_str());
  if (scans.size() < stamps.size()) {
    std::printf("  %zu scans have no pose within 1 ms in %s and are left out\n", stamps.size() - scans.size(),
                poses_path.c_str());
  }
  std::fflush(stdout);
  if (scans.size() < 2) {
    std::cerr << "likelihood_bias: " << scans.size() << " scans of " << bag_options.bag << " have an exact pose in "
              << poses_path << " (a pose's stamp must be within 1 ms of its scan's); at least two are needed\n";
    return 1;
  }

  int failures = 0;
  for (core::LikelihoodBiasOptions& run : runs) {
    run.filter = filter.value();
    const core::Result<core::LikelihoodBias> bias = core::MeasureLikelihoodBias(scans, poses, run);
    if (!bias.ok()) {
      std::cerr << "likelihood_bias: " << bias.status().message() << "\n";
      ++failures;
      continue;
    }
    std::printf("%s\n", core::FormatLikelihoodBias(run, bias.value()).c_str());
    std::fflush(stdout);
  }
  return failures == 0 ? 0 : 1;
}
