// dataset_to_bag --format dpslam|tinyslam IN OUT.bag [--rate HZ] [--max-range M]
// Converts a DP-SLAM log (Odometry/Laser lines, no stamps: synthesized at --rate) or a tinySLAM .dat
// file (wheel ticks through the diff-drive model) into a ROS bag through the same writer as
// carmen_to_bag: /scan, /odom, /tf, /tf_static.
#include "sar_slam/core/io/dpslam_log.h"
#include "sar_slam/core/io/tinyslam_log.h"
#include "sar_slam/ros/bag_writer.h"
#include "sar_slam/ros/dataset_conversion.h"

#include <charconv>
#include <cmath>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

namespace {

using namespace sar_slam;

constexpr char kUsage[] =
    "usage: dataset_to_bag --format dpslam|tinyslam IN OUT.bag [--rate HZ] [--max-range M]\n"
    "  dpslam    DP-SLAM log (Eliazar & Parr): `Odometry x y theta` / `Laser 181 r..` lines. It has no\n"
    "            stamps: scan k is stamped 1 + k / HZ s (--rate, default 5 Hz). --max-range M overrides\n"
    "            the detected no-return cap (loop5: 8.183 m).\n"
    "  tinyslam  tinySLAM .dat (Steux & El Hamzaoui): stamps, wheel ticks (2000/rev, r 0.077 m, axle\n"
    "            0.33 m) and 682 URG ranges in mm (0 = no return). --rate and --max-range do not apply.\n";

int UsageError(const std::string& message) {
  std::cerr << "dataset_to_bag: " << message << "\n" << kUsage;
  return 2;
}

std::optional<double> PositiveNumber(const std::string& value) {
  double parsed = 0.0;
  const auto [end, error] = std::from_chars(value.data(), value.data() + value.size(), parsed);
  if (error != std::errc() || end != value.data() + value.size() || !std::isfinite(parsed) || parsed <= 0.0) {
    return std::nullopt;
  }
  return parsed;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> positional;
  std::string format;
  std::optional<double> rate;
  std::optional<double> max_range;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-h" || arg == "--help") {
      std::cout << kUsage;
      return 0;
    }
    if (arg == "--format" || arg == "--rate" || arg == "--max-range") {
      if (i + 1 >= argc) return UsageError(arg + " needs a value");
      const std::string value = argv[++i];
      if (arg == "--format") {
        format = value;
        continue;
      }
      const std::optional<double> number = PositiveNumber(value);
      if (!number) return UsageError(arg + " must be a positive number, not '" + value + "'");
      (arg == "--rate" ? rate : max_range) = number;
    } else if (!arg.empty() && arg[0] == '-') {
      return UsageError("unknown option '" + arg + "'");
    } else {
      positional.push_back(arg);
    }
  }
  if (format != "dpslam" && format != "tinyslam") {
    return UsageError(format.empty() ? "--format is required" : "unknown format '" + format + "'");
  }
  if (format == "tinyslam" && (rate || max_range)) {
    return UsageError("--rate and --max-range apply to --format dpslam only (tinySLAM logs have stamps and mark "
                      "no-returns as 0)");
  }
  if (positional.size() != 2) return UsageError("expected IN and OUT.bag");
  const std::string& in_path = positional[0];
  const std::string& out_path = positional[1];

  core::OdometryScanLog log;
  try {
    if (format == "dpslam") {
      core::DpSlamReadOptions options;
      if (rate) options.rate_hz = *rate;
      options.max_range = max_range;
      log = core::ReadDpSlamLogFile(in_path, options);
      std::cout << "dataset_to_bag: DP-SLAM log, stamps synthesized at " << options.rate_hz << " Hz from "
                << options.first_stamp << " s\n";
    } else {
      log = core::ReadTinySlamLogFile(in_path);
      std::cout << "dataset_to_bag: tinySLAM log\n";
    }
  } catch (const std::exception& error) {
    std::cerr << "dataset_to_bag: " << error.what() << "\n";
    return 1;
  }
  if (log.scans.empty()) {
    std::cerr << "dataset_to_bag: '" << in_path << "' has no readable scan in " << log.lines_read
              << " lines; malformed lines: " << core::DescribeLineIssues(log.skipped) << "\n";
    return 1;
  }

  ros_bridge::ConversionReport report;
  std::string written;
  try {
    ros_bridge::BagWriter writer(out_path);
    report = ros_bridge::ConvertOdometryScanLog(log, writer);
    writer.Close();
    written = ros_bridge::FormatConversionReport(report, writer);
  } catch (const std::exception& error) {
    std::cerr << "dataset_to_bag: " << error.what() << "\n";
    return 1;
  }
  std::cout << "dataset_to_bag: " << in_path << " -> " << out_path << "\n"
            << "  lines read         " << log.lines_read << " (" << log.blank_lines << " blank)\n"
            << "  scans read         " << log.scans.size() << "\n"
            << "  malformed lines    " << core::DescribeLineIssues(log.skipped, 20, "                     ") << "\n"
            << "  no-return cap      " << (log.cap.active() || format == "dpslam" ? log.cap.Describe() : "none (0 mm)")
            << "; " << log.no_return_beams << " readings -> +inf, "
            << log.invalid_beams << " error codes -> NaN\n"
            << "  laser mount        base_link -> base_laser " << log.laser_mount << "\n"
            << written;
  if (report.scans_written == 0) {
    std::cerr << "dataset_to_bag: no scan could be written (see the skipped scans above)\n";
    return 1;
  }
  return 0;
}
