// bag_validate BAG [--allow-map-frame] [--gap-factor F]
// Checks a bag as a mapping input (monotonic stamps per topic, one scan geometry per topic, rates
// and gaps, tf tree sanity) and prints a readable report; exits 1 when it finds an error.
// The checks are listed in sar_slam/ros/bag_validator.h.
#include "sar_slam/ros/bag_validator.h"

#include <charconv>
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

namespace {

constexpr char kUsage[] =
    "usage: bag_validate BAG [--allow-map-frame] [--gap-factor F]\n"
    "  Checks BAG as a mapping input and prints a report; exit 1 when it has errors.\n"
    "  --allow-map-frame  a map frame in tf is not an error (localization inputs)\n"
    "  --gap-factor F     report gaps longer than F median periods (default 5)\n";

int UsageError(const std::string& message) {
  std::cerr << "bag_validate: " << message << "\n" << kUsage;
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  sar_slam::ros_bridge::BagValidateOptions options;
  std::vector<std::string> positional;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-h" || arg == "--help") {
      std::cout << kUsage;
      return 0;
    }
    if (arg == "--allow-map-frame") {
      options.allow_map_frame = true;
    } else if (arg == "--gap-factor") {
      if (i + 1 >= argc) return UsageError("--gap-factor needs a value");
      const std::string value = argv[++i];
      double parsed = 0.0;
      const auto [end, error] = std::from_chars(value.data(), value.data() + value.size(), parsed);
      if (error != std::errc() || end != value.data() + value.size() || !std::isfinite(parsed) || parsed <= 1.0) {
        return UsageError("--gap-factor must be a number above 1, not '" + value + "'");
      }
      options.gap_factor = parsed;
    } else if (!arg.empty() && arg[0] == '-') {
      return UsageError("unknown option '" + arg + "'");
    } else {
      positional.push_back(arg);
    }
  }
  if (positional.size() != 1) return UsageError("expected one BAG");
  try {
    const sar_slam::ros_bridge::BagReport report = sar_slam::ros_bridge::ValidateBag(positional[0], options);
    std::cout << sar_slam::ros_bridge::FormatBagReport(report);
    return report.errors() == 0 ? 0 : 1;
  } catch (const std::exception& error) {
    std::cerr << "bag_validate: " << error.what() << "\n";
    return 1;
  }
}
