#include "sar_slam/core/io/dpslam_log.h"

#include "sar_slam/core/io/carmen_log.h"
#include "sar_slam/core/io/text_fields.h"
#include "field_problem.h"

#include <cmath>
#include <fstream>
#include <istream>
#include <optional>
#include <string_view>

namespace sar_slam::core {
namespace {

using io_detail::FieldProblem;
using io_detail::Problem;

std::optional<Problem> ParseOdometry(const std::vector<std::string_view>& fields, Pose2D* pose) {
  if (fields.size() < 4) {
    return Problem{LineProblem::kTruncated,
                   "Odometry is truncated: " + std::to_string(fields.size()) + " fields, it needs 4 (Odometry x y theta)"};
  }
  if (fields.size() > 4) {
    return Problem{LineProblem::kExtraFields,
                   "Odometry has " + std::to_string(fields.size()) + " fields, expected 4 (Odometry x y theta)"};
  }
  double values[3] = {0.0, 0.0, 0.0};
  const char* names[3] = {"x", "y", "theta"};
  for (std::size_t i = 0; i < 3; ++i) {
    if (auto problem = FieldProblem(ParseReal(fields[i + 1], &values[i]), std::string("Odometry ") + names[i], i + 1,
                                     fields[i + 1])) {
      return problem;
    }
  }
  *pose = Pose2D(values[0], values[1], NormalizeAngle(values[2]));
  return std::nullopt;
}

std::optional<Problem> ParseLaser(const std::vector<std::string_view>& fields, std::size_t max_beams,
                                  std::vector<double>* readings) {
  if (fields.size() < 2) return Problem{LineProblem::kTruncated, "Laser is truncated: no beam count"};
  std::int64_t n = 0;
  const FieldParse count = ParseInteger(fields[1], &n);
  if (count != FieldParse::kOk || n <= 0 || static_cast<std::uint64_t>(n) > max_beams) {
    return Problem{LineProblem::kBadCount, "Laser beam count " + QuoteField(fields[1]) + " is not a count in 1.." +
                                               std::to_string(max_beams)};
  }
  const std::size_t beams = static_cast<std::size_t>(n);
  if (fields.size() != beams + 2) {
    const std::size_t carried = fields.size() - 2;
    if (carried < beams) {
      // A line that stops early and one with a miscounted beam number look alike here; DP-SLAM
      // lines have no trailer to tell them apart, so both are named by what is known.
      return Problem{LineProblem::kTruncated, "Laser declares " + std::to_string(beams) + " beams but carries " +
                                                  std::to_string(carried) + " readings (truncated line)"};
    }
    return Problem{LineProblem::kWrongBeamCount,
                   "Laser declares " + std::to_string(beams) + " beams but carries " + std::to_string(carried) + " readings"};
  }
  readings->resize(beams);
  for (std::size_t i = 0; i < beams; ++i) {
    if (auto problem = FieldProblem(ParseReal(fields[i + 2], &(*readings)[i]),
                                     "Laser reading " + std::to_string(i + 1), i + 2, fields[i + 2])) {
      return problem;
    }
  }
  return std::nullopt;
}

}  // namespace

std::string DpSlamReadOptions::Validate() const {
  if (!std::isfinite(rate_hz) || rate_hz <= 0.0) return "rate_hz must be a positive number of scans per second";
  if (!std::isfinite(first_stamp) || first_stamp <= 0.0) return "first_stamp must be positive (ROS time 0 is unset)";
  if (max_range && (!std::isfinite(*max_range) || *max_range <= 0.0)) return "max_range must be positive";
  if (max_beams == 0) return "max_beams must be at least 1";
  const std::string cap = cap_detection.Validate();
  return cap.empty() ? "" : "cap_detection: " + cap;
}

OdometryScanLog ReadDpSlamLog(std::istream& in, const DpSlamReadOptions& options) {
  const std::string invalid = options.Validate();
  if (!invalid.empty()) throw std::invalid_argument("DP-SLAM reader: " + invalid);

  OdometryScanLog log;
  std::vector<std::vector<double>> readings;
  // The odometry a Laser line pairs with: the last good Odometry line, cleared once used or when
  // an Odometry line is malformed (a stale pose must not be attached to a later scan).
  std::optional<Pose2D> odometry;
  bool odometry_line_was_bad = false;
  std::size_t laser_lines = 0;
  std::string line;
  std::size_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    const std::vector<std::string_view> fields = SplitFields(line);
    if (fields.empty()) {
      ++log.blank_lines;
      continue;
    }
    if (fields[0] == "Odometry") {
      Pose2D pose;
      if (auto problem = ParseOdometry(fields, &pose)) {
        log.skipped.Add(number, problem->kind, problem->what);
        odometry.reset();
        odometry_line_was_bad = true;
      } else {
        ++log.odometry_lines;
        odometry = pose;
        odometry_line_was_bad = false;
      }
      continue;
    }
    if (fields[0] != "Laser") {
      log.skipped.Add(number, LineProblem::kUnknownLine,
                      "not a DP-SLAM line: the first field " + QuoteField(fields[0]) + " is neither Odometry nor Laser");
      continue;
    }
    const double stamp = options.first_stamp + static_cast<double>(laser_lines) / options.rate_hz;
    ++laser_lines;
    std::vector<double> values;
    if (auto problem = ParseLaser(fields, options.max_beams, &values)) {
      log.skipped.Add(number, problem->kind, problem->what);
      continue;
    }
    if (!odometry) {
      log.skipped.Add(number, LineProblem::kLaserWithoutOdometry,
                      odometry_line_was_bad ? "Laser follows a malformed Odometry line"
                                            : "Laser has no Odometry line before it");
      continue;
    }
    OdometryScan scan;
    scan.line = number;
    scan.stamp = stamp;
    scan.odometry = *odometry;
    odometry.reset();
    log.scans.push_back(std::move(scan));
    readings.push_back(std::move(values));
  }
  if (in.bad()) throw DatasetIoError("DP-SLAM: reading the log failed (stream error) after line " + std::to_string(number));
  log.lines_read = number;

  ReadingHistogram histogram;
  double largest = 0.0;
  for (const std::vector<double>& values : readings) {
    for (double value : values) {
      histogram.Add(value);
      if (value > largest) largest = value;
    }
  }
  log.cap = ChooseNoReturnCap(histogram, options.max_range, options.cap_detection);
  for (std::size_t k = 0; k < log.scans.size(); ++k) {
    LaserScan& scan = log.scans[k].scan;
    const BeamGeometry geometry = CarmenBeamGeometry(readings[k].size());
    scan.stamp = log.scans[k].stamp;
    scan.angle_min = static_cast<float>(geometry.angle_min);
    scan.angle_increment = static_cast<float>(geometry.angle_increment);
    scan.range_min = 0.0f;
    scan.range_max = static_cast<float>(log.cap.active() ? log.cap.value : largest);
    scan.ranges.resize(readings[k].size());
    for (std::size_t i = 0; i < readings[k].size(); ++i) {
      scan.ranges[i] = ApplyNoReturnCap(readings[k][i], log.cap);
      log.no_return_beams += std::isinf(scan.ranges[i]);
    }
  }
  return log;
}

OdometryScanLog ReadDpSlamLogFile(const std::string& path, const DpSlamReadOptions& options) {
  std::ifstream in(path);
  if (!in) throw DatasetIoError("DP-SLAM: cannot open '" + path + "'");
  return ReadDpSlamLog(in, options);
}

}  // namespace sar_slam::core
