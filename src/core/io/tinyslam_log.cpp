#include "sar_slam/core/io/tinyslam_log.h"

#include "sar_slam/core/io/text_fields.h"
#include "field_problem.h"

#include <cmath>
#include <fstream>
#include <istream>
#include <limits>
#include <optional>
#include <string_view>

namespace sar_slam::core {
namespace {

constexpr std::size_t kStampField = 0;
constexpr std::size_t kLeftTicksField = 2;
constexpr std::size_t kRightTicksField = 3;
constexpr std::size_t kFirstRangeField = 25;  // t_us, one ignored, q1, q2, 21 ignored
// URG distances below this (mm) are error codes, not measurements (SCIP 2.0).
constexpr double kUrgErrorCodeLimitMm = 20.0;

using io_detail::FieldProblem;
using io_detail::Problem;

struct RawLine {
  std::int64_t stamp_us = 0;
  std::int64_t left = 0;
  std::int64_t right = 0;
  std::vector<double> ranges_mm;
};

std::optional<Problem> ParseLine(const std::vector<std::string_view>& fields, std::size_t beams, RawLine* raw) {
  const std::size_t expected = kFirstRangeField + beams;
  if (fields.size() < expected) {
    return Problem{LineProblem::kTruncated, "tinySLAM line is truncated: " + std::to_string(fields.size()) +
                                                " fields, it needs " + std::to_string(expected)};
  }
  if (fields.size() > expected) {
    return Problem{LineProblem::kExtraFields,
                   "tinySLAM line has " + std::to_string(fields.size()) + " fields, expected " + std::to_string(expected)};
  }
  if (auto problem = FieldProblem(ParseInteger(fields[kStampField], &raw->stamp_us), "t_us", kStampField,
                                  fields[kStampField], "an integer")) {
    return problem;
  }
  if (auto problem = FieldProblem(ParseInteger(fields[kLeftTicksField], &raw->left), "q1 (left ticks)",
                                  kLeftTicksField, fields[kLeftTicksField], "an integer")) {
    return problem;
  }
  if (auto problem = FieldProblem(ParseInteger(fields[kRightTicksField], &raw->right), "q2 (right ticks)",
                                  kRightTicksField, fields[kRightTicksField], "an integer")) {
    return problem;
  }
  raw->ranges_mm.resize(beams);
  for (std::size_t i = 0; i < beams; ++i) {
    const std::size_t index = kFirstRangeField + i;
    double value = 0.0;
    if (auto problem = FieldProblem(ParseReal(fields[index], &value), "range " + std::to_string(i + 1), index,
                                    fields[index])) {
      return problem;
    }
    raw->ranges_mm[i] = value;
  }
  return std::nullopt;
}

}  // namespace

std::string TinySlamOptions::Validate() const {
  if (!std::isfinite(ticks_per_revolution) || ticks_per_revolution <= 0.0) return "ticks_per_revolution must be positive";
  const std::string drive = Drive().Validate();
  if (!drive.empty()) return "drive: " + drive;
  if (!std::isfinite(laser_x)) return "laser_x must be finite";
  if (beams < 2) return "beams must be at least 2";
  if (!std::isfinite(first_beam_deg) || !std::isfinite(last_beam_deg) || !(first_beam_deg < last_beam_deg)) {
    return "first_beam_deg must be below last_beam_deg";
  }
  if (!(range_min >= 0.0) || !(range_max > range_min) || !std::isfinite(range_max)) {
    return "range_min must be >= 0 and below a finite range_max";
  }
  return "";
}

OdometryScanLog ReadTinySlamLog(std::istream& in, const TinySlamOptions& options) {
  const std::string invalid = options.Validate();
  if (!invalid.empty()) throw std::invalid_argument("tinySLAM reader: " + invalid);

  OdometryScanLog log;
  log.laser_mount = Pose2D(options.laser_x, 0.0, 0.0);
  log.cap.source = CapSource::kNone;  // no-returns are written as 0, not as a cap
  const double deg = M_PI / 180.0;
  const double radians_per_tick = 2.0 * M_PI / options.ticks_per_revolution;
  const DiffDriveParams drive = options.Drive();
  std::optional<RawLine> previous;
  Pose2D pose;

  std::string line;
  std::size_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    const std::vector<std::string_view> fields = SplitFields(line);
    if (fields.empty()) {
      ++log.blank_lines;
      continue;
    }
    RawLine raw;
    if (auto problem = ParseLine(fields, options.beams, &raw)) {
      log.skipped.Add(number, problem->kind, problem->what);
      continue;
    }
    // Ticks are cumulative, so a skipped line only merges two steps into one arc.
    if (previous) {
      const double left = static_cast<double>(raw.left - previous->left) * radians_per_tick;
      const double right = static_cast<double>(raw.right - previous->right) * radians_per_tick;
      pose = IntegrateDiffDrive(pose, left, right, drive);
    }
    OdometryScan scan;
    scan.line = number;
    scan.stamp = static_cast<double>(raw.stamp_us) * 1e-6;
    scan.odometry = pose;
    LaserScan& laser = scan.scan;
    laser.stamp = scan.stamp;
    laser.angle_min = static_cast<float>(options.first_beam_deg * deg);
    laser.angle_increment =
        static_cast<float>((options.last_beam_deg - options.first_beam_deg) * deg / static_cast<double>(options.beams - 1));
    laser.range_min = static_cast<float>(options.range_min);
    laser.range_max = static_cast<float>(options.range_max);
    laser.ranges.resize(options.beams);
    for (std::size_t i = 0; i < options.beams; ++i) {
      const double mm = raw.ranges_mm[i];
      if (mm == 0.0) {
        laser.ranges[i] = std::numeric_limits<float>::infinity();
        ++log.no_return_beams;
      } else if (mm < kUrgErrorCodeLimitMm) {
        laser.ranges[i] = std::numeric_limits<float>::quiet_NaN();
        ++log.invalid_beams;
      } else {
        laser.ranges[i] = static_cast<float>(mm * 1e-3);
      }
    }
    log.scans.push_back(std::move(scan));
    previous = std::move(raw);
  }
  if (in.bad()) throw DatasetIoError("tinySLAM: reading the log failed (stream error) after line " + std::to_string(number));
  log.lines_read = number;
  return log;
}

OdometryScanLog ReadTinySlamLogFile(const std::string& path, const TinySlamOptions& options) {
  std::ifstream in(path);
  if (!in) throw DatasetIoError("tinySLAM: cannot open '" + path + "'");
  return ReadTinySlamLog(in, options);
}

}  // namespace sar_slam::core
