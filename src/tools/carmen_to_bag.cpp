// carmen_to_bag IN.log OUT.bag [--max-range M]
// Converts a CARMEN log (Radish / Freiburg datasets) into a ROS bag: /scan, /odom, /tf, /tf_static
// and, when the log has TRUEPOS lines, /ground_truth/odom. The policy (odometry source, mounts,
// dropped stamps) is documented in sar_slam/ros/dataset_conversion.h; the summary printed at the end
// says what was written and what was skipped and why.
#include "sar_slam/core/io/carmen_log.h"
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
    "usage: carmen_to_bag IN.log OUT.bag [--max-range M]\n"
    "  Converts a CARMEN log into a ROS bag (/scan, /odom, /tf, /tf_static, /ground_truth/odom).\n"
    "  --max-range M  readings at or above M metres are no-returns (+inf); by default the log's\n"
    "                 no-return cap is detected from its readings (intel 81.83, aces 50, malaga 81.9).\n";

int UsageError(const std::string& message) {
  std::cerr << "carmen_to_bag: " << message << "\n" << kUsage;
  return 2;
}

std::string Records(const std::map<std::string, std::size_t>& counts) {
  if (counts.empty()) return "none";
  std::string text;
  for (const auto& [name, count] : counts) text += (text.empty() ? "" : ", ") + name + " " + std::to_string(count);
  return text;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> positional;
  std::optional<double> max_range;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-h" || arg == "--help") {
      std::cout << kUsage;
      return 0;
    }
    if (arg == "--max-range") {
      if (i + 1 >= argc) return UsageError("--max-range needs a value in metres");
      const std::string value = argv[++i];
      double parsed = 0.0;
      const auto [end, error] = std::from_chars(value.data(), value.data() + value.size(), parsed);
      if (error != std::errc() || end != value.data() + value.size() || !std::isfinite(parsed) || parsed <= 0.0) {
        return UsageError("--max-range must be a positive number of metres, not '" + value + "'");
      }
      max_range = parsed;
    } else if (!arg.empty() && arg[0] == '-') {
      return UsageError("unknown option '" + arg + "'");
    } else {
      positional.push_back(arg);
    }
  }
  if (positional.size() != 2) return UsageError("expected IN.log and OUT.bag");
  const std::string& in_path = positional[0];
  const std::string& out_path = positional[1];

  core::CarmenReadOptions read_options;
  read_options.max_range = max_range;
  core::CarmenLog log;
  try {
    log = core::ReadCarmenLogFile(in_path, read_options);
  } catch (const std::exception& error) {
    std::cerr << "carmen_to_bag: " << error.what() << "\n";
    return 1;
  }
  const core::CarmenSummary& summary = log.summary;
  if (log.lasers.empty()) {
    std::cerr << "carmen_to_bag: '" << in_path << "' has no readable laser line (FLASER, RLASER, RAWLASER1..4, "
              << "ROBOTLASER1) in " << summary.lines_read << " lines; malformed lines: "
              << core::DescribeLineIssues(summary.skipped) << "\n";
    return 1;
  }

  ros_bridge::ConversionReport report;
  std::string written;
  try {
    ros_bridge::BagWriter writer(out_path);
    report = ros_bridge::ConvertCarmenLog(log, writer);
    writer.Close();
    written = ros_bridge::FormatConversionReport(report, writer);
  } catch (const std::exception& error) {
    std::cerr << "carmen_to_bag: " << error.what() << "\n";
    return 1;
  }

  std::cout << "carmen_to_bag: " << in_path << " -> " << out_path << "\n"
            << "  lines read         " << summary.lines_read << " (" << summary.comment_lines << " comments, "
            << summary.blank_lines << " blank)\n"
            << "  records            " << Records(summary.records) << "\n"
            << "  unused types       " << Records(summary.unused_types) << "\n"
            << "  malformed lines    " << core::DescribeLineIssues(summary.skipped, 20, "                     ")
            << "\n"
            << "  no-return cap      " << summary.cap.Describe() << "; " << summary.no_return_beams
            << " readings -> +inf\n"
            << written;
  if (report.scans_written == 0) {
    std::cerr << "carmen_to_bag: no scan could be written (see the skipped scans above)\n";
    return 1;
  }
  return 0;
}
