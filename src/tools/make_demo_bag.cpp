// make_demo_bag: generates the project's own demo bag: a robot with a URG-04LX driving the office
// loop demo world (core/sim/drive.h) with drifting wheel odometry, written through the BagWriter
// like a recorded robot (/scan, /odom, /tf, /tf_static, /ground_truth/odom).
//   make_demo_bag OUT.bag [--seed N]
#include "sar_slam/core/io/text_fields.h"
#include "sar_slam/core/sim/drive.h"
#include "sar_slam/ros/bag_writer.h"

#include <ros/time.h>

#include <cstdint>
#include <cstdio>
#include <iostream>
#include <limits>
#include <string>

int main(int argc, char** argv) {
  ros::Time::init();
  const char kUsage[] = "usage: make_demo_bag OUT.bag [--seed N]\n";
  if (argc >= 2 && (std::string(argv[1]) == "-h" || std::string(argv[1]) == "--help")) {
    std::cout << kUsage;
    return 0;
  }
  if ((argc != 2 && argc != 4) || argv[1][0] == '-') {  // an option is not a bag's name
    std::cerr << kUsage;
    return 2;
  }
  sar_slam::core::DriveOptions options;
  if (argc == 4) {
    if (std::string(argv[2]) != "--seed") {
      std::cerr << "make_demo_bag: unknown argument '" << argv[2] << "'\n" << kUsage;
      return 2;
    }
    if (!sar_slam::core::ParseCountArgument(argv[3], 0, std::numeric_limits<std::uint64_t>::max(), &options.seed)) {
      std::cerr << "make_demo_bag: --seed must be a non-negative integer (got '" << argv[3] << "')\n";
      return 2;
    }
  }
  const sar_slam::core::DemoScenario demo = sar_slam::core::OfficeLoopDemo();
  // Bag time starts at a fixed, plausible epoch so that the same seed gives the same bag.
  constexpr double kStartStamp = 1700000000.0;
  const auto frames = sar_slam::core::DriveWaypoints(demo.world, demo.start, demo.waypoints, kStartStamp, options);
  try {
    sar_slam::ros_bridge::BagWriter writer(argv[1]);
    writer.SetLaserMount(options.laser_mount);
    for (const auto& frame : frames) {
      writer.WriteOdometry(frame.stamp, frame.odom);
      writer.WriteGroundTruth(frame.stamp, frame.truth);
      writer.WriteScan(frame.scan);
    }
    writer.Close();
  } catch (const sar_slam::ros_bridge::BagWriterError& e) {
    std::cerr << "make_demo_bag: " << e.what() << "\n";
    return 1;
  }
  const double seconds = frames.back().stamp - frames.front().stamp;
  std::printf("make_demo_bag: %zu scans over %.1f s (%s, seed %llu) written to %s\n", frames.size(), seconds,
              options.laser.name.c_str(), static_cast<unsigned long long>(options.seed), argv[1]);
  return 0;
}
