// record_scenario: drives a simulated robot through a scene along a route and records the run in a
// bag in simulated time (see ros/scenario_recorder.h for the topics).
//   record_scenario --scene NAME_OR_YAML --seed N --route ROUTE.yaml --out BAG [--duration S]
//                   [--no-stereo] [--robot pioneer3dx|crawler] [--laser NAME] [--format png|jpeg]
// A scene or route given by name is config/scenes/NAME.yaml (config/scenes/routes/NAME.yaml) of
// the sar_slam package.
#include "sar_slam/core/io/text_fields.h"
#include "sar_slam/ros/bag_writer.h"
#include "sar_slam/ros/scenario_recorder.h"

#include <ros/package.h>
#include <ros/time.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <map>
#include <string>

namespace {

constexpr char kUsage[] =
    "usage: record_scenario --scene NAME_OR_YAML --seed N --route ROUTE.yaml --out BAG [--duration S]\n"
    "                       [--no-stereo] [--robot pioneer3dx|crawler] [--laser NAME] [--format png|jpeg]\n";

std::string Resolve(const std::string& arg, const std::string& folder) {
  if (arg.find('/') != std::string::npos || (arg.size() > 5 && arg.substr(arg.size() - 5) == ".yaml")) return arg;
  return ros::package::getPath("sar_slam") + "/" + folder + "/" + arg + ".yaml";
}

int Fail(const std::string& message) {
  std::cerr << "record_scenario: " << message << "\n" << kUsage;
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  ros::Time::init();
  std::map<std::string, std::string> args;
  bool no_stereo = false;
  for (int i = 1; i < argc; ++i) {
    const std::string key = argv[i];
    if (key == "--no-stereo") {
      no_stereo = true;
      continue;
    }
    static const char* const kValued[] = {"--scene",    "--seed",  "--route", "--out",
                                          "--duration", "--robot", "--laser", "--format"};
    if (std::find(std::begin(kValued), std::end(kValued), key) == std::end(kValued)) {
      return Fail("unknown argument '" + key + "'");
    }
    if (i + 1 >= argc) return Fail(key + " needs a value");
    args[key] = argv[++i];
  }
  for (const char* required : {"--scene", "--seed", "--route", "--out"}) {
    if (args.count(required) == 0) return Fail(std::string(required) + " is required");
  }
  sar_slam::ros_bridge::ScenarioOptions options;
  std::uint64_t seed = 0;
  if (!sar_slam::core::ParseCountArgument(args["--seed"], 0, 2147483647, &seed) ||
      (args.count("--duration") && !sar_slam::core::ParsePositiveArgument(args["--duration"], &options.duration))) {
    return Fail("--seed must be an integer in 0..2147483647 and --duration a positive number of seconds");
  }
  options.sim.seed = static_cast<int>(seed);
  if (args.count("--robot")) options.sim.robot = args["--robot"];
  if (args.count("--laser")) options.sim.laser = args["--laser"];
  if (args.count("--format")) options.image_format = args["--format"];
  if (no_stereo) options.sim.stereo_rate = 0.0;
  const sar_slam::core::Status valid = options.sim.Validate();
  if (!valid.ok()) return Fail(valid.message());

  const auto scene = sar_slam::core::LoadScene(Resolve(args["--scene"], "config/scenes"));
  if (!scene.ok()) return Fail(scene.error());
  const auto route = sar_slam::core::LoadRoute(Resolve(args["--route"], "config/scenes/routes"));
  if (!route.ok()) return Fail(route.error());
  options.route = route.value();
  try {
    const auto s = sar_slam::ros_bridge::RecordScenario(scene.value(), options, args["--out"]);
    std::printf("record_scenario: %s, seed %d: %.1f s simulated, %zu scans, %zu odometry, %zu stereo pairs, "
                "%zu collisions, route %s -> %s\n",
                scene.value().name.c_str(), options.sim.seed, s.seconds, s.scans, s.odometry, s.stereo_pairs,
                s.collisions, s.route_completed ? "completed" : "not completed", args["--out"].c_str());
  } catch (const std::exception& e) {
    std::cerr << "record_scenario: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
