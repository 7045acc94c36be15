#include "sar_slam/core/io/carmen_log.h"

#include "sar_slam/core/io/text_fields.h"
#include "field_problem.h"

#include <cctype>
#include <cmath>
#include <fstream>
#include <istream>
#include <limits>
#include <sstream>
#include <string_view>
#include <utility>

namespace sar_slam::core {
namespace {

using Fields = std::vector<std::string_view>;

using io_detail::FieldProblem;
using io_detail::Problem;

// Reads typed values out of the fields of one line, remembering the first problem.
class LineReader {
 public:
  LineReader(const Fields& fields, std::string_view message) : fields_(fields), message_(message) {}

  bool Real(std::size_t index, const std::string& name, double* value) {
    if (problem_) return false;
    if (auto problem = FieldProblem(ParseReal(fields_[index], value), std::string(message_) + " " + name, index,
                                    fields_[index])) {
      problem_ = std::move(*problem);
      return false;
    }
    return true;
  }

  bool Pose(std::size_t index, const std::string& prefix, Pose2D* pose) {
    double x = 0.0;
    double y = 0.0;
    double theta = 0.0;
    if (!Real(index, prefix + "x", &x) || !Real(index + 1, prefix + "y", &y) ||
        !Real(index + 2, prefix + "theta", &theta)) {
      return false;
    }
    *pose = Pose2D(x, y, NormalizeAngle(theta));
    return true;
  }

  // A count of items (beams, remissions): a non-negative integer no larger than `max`.
  bool Count(std::size_t index, const std::string& name, std::size_t max, std::size_t* count) {
    if (problem_) return false;
    std::int64_t value = 0;
    const FieldParse parse = ParseInteger(fields_[index], &value);
    if (parse == FieldParse::kOk && value >= 0 && static_cast<std::uint64_t>(value) <= max) {
      *count = static_cast<std::size_t>(value);
      return true;
    }
    std::string why = "is not a count";
    if (parse == FieldParse::kOk) why = value < 0 ? "is negative" : "exceeds " + std::to_string(max);
    Fail(LineProblem::kBadCount, name, index, why);
    return false;
  }

  void Fail(LineProblem kind, std::string what) {
    if (!problem_) problem_ = Problem{kind, std::move(what)};
  }

  const std::optional<Problem>& problem() const { return problem_; }

 private:
  void Fail(LineProblem kind, const std::string& name, std::size_t index, const std::string& why) {
    Fail(kind, std::string(message_) + " " + name + " (field " + std::to_string(index + 1) + ") " +
                   QuoteField(fields_[index]) + " " + why);
  }

  const Fields& fields_;
  std::string_view message_;
  std::optional<Problem> problem_;
};

bool IsNumeric(std::string_view field) {
  double value = 0.0;
  const FieldParse parse = ParseReal(field, &value);
  return parse == FieldParse::kOk || parse == FieldParse::kNonFinite;
}

// CARMEN message names are upper-case words ("NEFF", "GPSNMEA", "RAWLASER1").
bool IsMessageName(std::string_view field) {
  if (field.empty() || !std::isupper(static_cast<unsigned char>(field.front()))) return false;
  for (char c : field) {
    if (!std::isupper(static_cast<unsigned char>(c)) && !std::isdigit(static_cast<unsigned char>(c)) && c != '_') {
      return false;
    }
  }
  return true;
}

// Checks the field count of a message whose timestamp is field `stamp_index`: it is followed by
// `host logger_timestamp`, or (old format) ends the line. For laser lines the beam count decides
// where the stamp is; a count that does not match the line is told apart from a truncated line by
// the host name, a text field that sits second to last in a complete line.
std::optional<Problem> CheckLayout(const Fields& fields, std::string_view message, std::size_t stamp_index,
                                   std::size_t first_reading, std::optional<std::size_t> beams) {
  const std::size_t size = fields.size();
  // A numeric host name ("0") is accepted when the count matches.
  if (size == stamp_index + 3) return std::nullopt;
  const std::string name(message);
  const std::string needed = std::to_string(stamp_index + 3) + " fields (" + std::to_string(stamp_index + 1) +
                             " without host and logger stamp)";
  const auto is_text = [&](std::size_t index) { return index >= first_reading && !IsNumeric(fields[index]); };
  const auto miscount = [&](std::size_t implied_stamp) -> std::optional<Problem> {
    if (!beams) return std::nullopt;
    const std::ptrdiff_t carried = static_cast<std::ptrdiff_t>(*beams) + static_cast<std::ptrdiff_t>(implied_stamp) -
                                   static_cast<std::ptrdiff_t>(stamp_index);
    if (carried < 0) return std::nullopt;
    return Problem{LineProblem::kWrongBeamCount, name + " declares " + std::to_string(*beams) +
                                                     " beams but carries " + std::to_string(carried) + " readings"};
  };
  const auto truncated = [&]() {
    return Problem{LineProblem::kTruncated, name + " is truncated: " + std::to_string(size) + " fields, " +
                                                (beams ? std::to_string(*beams) + " beams need " : "it needs ") +
                                                needed};
  };
  const auto extra = [&]() {
    if (beams) {
      return Problem{LineProblem::kWrongBeamCount, name + " declares " + std::to_string(*beams) +
                                                       " beams but has " + std::to_string(size) + " fields; " +
                                                       needed + " expected"};
    }
    return Problem{LineProblem::kExtraFields, name + " has " + std::to_string(size) + " fields; " + needed + " expected"};
  };
  if (size >= 2 && is_text(size - 2)) {
    // A complete line `... timestamp host logger_timestamp` whose stamp is not where the count says.
    if (auto problem = miscount(size - 3)) return problem;
    return size - 3 < stamp_index ? truncated() : extra();
  }
  if (size >= 1 && is_text(size - 1)) {
    // `... timestamp host`: cut after the host name, or a miscounted line cut there.
    if (size - 2 == stamp_index) {
      return Problem{LineProblem::kTruncated, name + " is truncated: it ends after the host name, the logger timestamp is missing"};
    }
    if (auto problem = miscount(size - 2)) return problem;
    return size - 2 < stamp_index ? truncated() : extra();
  }
  if (size == stamp_index + 1) return std::nullopt;
  return size < stamp_index + 1 ? truncated() : extra();
}

// Reads the timestamp and, when present, the logger timestamp (the host name is free text).
bool ReadStamp(LineReader& reader, const Fields& fields, std::size_t stamp_index, double* stamp) {
  if (!reader.Real(stamp_index, "timestamp", stamp)) return false;
  double logger_stamp = 0.0;
  if (fields.size() == stamp_index + 3 && !reader.Real(stamp_index + 2, "logger_timestamp", &logger_stamp)) {
    return false;
  }
  return true;
}

// The laser line being read, with its readings before the cap is known.
struct PendingLaser {
  CarmenLaser laser;
  std::vector<double> readings;
  std::vector<double> remissions;
};

std::optional<Problem> ReadReadings(LineReader& reader, std::size_t first, std::size_t count, const char* what,
                                    std::vector<double>* values) {
  values->resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    if (!reader.Real(first + i, std::string(what) + " " + std::to_string(i + 1), &(*values)[i])) {
      return reader.problem();
    }
  }
  return std::nullopt;
}

// FLASER / RLASER: n r1..rn x y theta odom_x odom_y odom_theta timestamp [host logger_timestamp].
std::optional<Problem> ParseOldLaser(const Fields& fields, std::size_t max_beams, PendingLaser* pending) {
  const std::string_view name = fields[0];
  LineReader reader(fields, name);
  if (fields.size() < 2) return Problem{LineProblem::kTruncated, std::string(name) + " is truncated: no beam count"};
  std::size_t n = 0;
  if (!reader.Count(1, "beam count", max_beams, &n)) return reader.problem();
  if (n == 0) return Problem{LineProblem::kBadCount, std::string(name) + " declares 0 beams"};
  const std::size_t stamp_index = n + 8;
  if (auto problem = CheckLayout(fields, name, stamp_index, 2, n)) return problem;
  CarmenLaser& laser = pending->laser;
  laser.type = name == "FLASER" ? CarmenLaserType::kFlaser : CarmenLaserType::kRlaser;
  laser.laser_number = name == "FLASER" ? 1 : 2;
  laser.has_poses = true;
  if (auto problem = ReadReadings(reader, 2, n, "reading", &pending->readings)) return problem;
  if (!reader.Pose(n + 2, "", &laser.laser_pose) || !reader.Pose(n + 5, "odom_", &laser.odometry) ||
      !ReadStamp(reader, fields, stamp_index, &laser.stamp)) {
    return reader.problem();
  }
  const BeamGeometry geometry = CarmenBeamGeometry(n);
  laser.scan.angle_min = static_cast<float>(geometry.angle_min);
  laser.scan.angle_increment = static_cast<float>(geometry.angle_increment);
  return std::nullopt;
}

// RAWLASER1..4 and ROBOTLASER1..2: laser_type start_angle fov resolution max_range accuracy remission_mode
// n r.. m e.. [ROBOTLASER: 11 pose and velocity fields] timestamp [host logger_timestamp].
std::optional<Problem> ParseNewLaser(const Fields& fields, bool robot_laser, int number, std::size_t max_beams,
                                     PendingLaser* pending) {
  const std::string_view name = fields[0];
  const std::string label(name);
  LineReader reader(fields, name);
  constexpr std::size_t kBeamCountIndex = 8;
  if (fields.size() <= kBeamCountIndex) {
    return Problem{LineProblem::kTruncated,
                   label + " is truncated: " + std::to_string(fields.size()) + " fields, the beam count is field 9"};
  }
  double laser_type = 0.0;
  double start_angle = 0.0;
  double fov = 0.0;
  double resolution = 0.0;
  double max_range = 0.0;
  double accuracy = 0.0;
  double remission_mode = 0.0;
  if (!reader.Real(1, "laser_type", &laser_type) || !reader.Real(2, "start_angle", &start_angle) ||
      !reader.Real(3, "fov", &fov) || !reader.Real(4, "angular_resolution", &resolution) ||
      !reader.Real(5, "max_range", &max_range) || !reader.Real(6, "accuracy", &accuracy) ||
      !reader.Real(7, "remission_mode", &remission_mode)) {
    return reader.problem();
  }
  std::size_t n = 0;
  if (!reader.Count(kBeamCountIndex, "beam count", max_beams, &n)) return reader.problem();
  if (n == 0) return Problem{LineProblem::kBadCount, label + " declares 0 beams"};
  const std::size_t remission_count_index = kBeamCountIndex + 1 + n;
  if (fields.size() <= remission_count_index) {
    return Problem{LineProblem::kTruncated, label + " is truncated: " + std::to_string(fields.size()) +
                                                " fields, " + std::to_string(n) + " beams need more than " +
                                                std::to_string(remission_count_index + 1)};
  }
  std::size_t m = 0;
  if (!reader.Count(remission_count_index, "remission count", max_beams, &m)) return reader.problem();
  const std::size_t poses_index = remission_count_index + 1 + m;
  const std::size_t stamp_index = poses_index + (robot_laser ? 11 : 0);
  if (auto problem = CheckLayout(fields, name, stamp_index, kBeamCountIndex + 1, n)) return problem;
  if (!(resolution > 0.0)) {
    return Problem{LineProblem::kBadCount, label + " angular_resolution " + QuoteField(fields[4]) + " is not positive"};
  }
  CarmenLaser& laser = pending->laser;
  laser.type = robot_laser ? CarmenLaserType::kRobotLaser : CarmenLaserType::kRawLaser;
  laser.laser_number = number;
  laser.max_range_field = max_range;
  if (auto problem = ReadReadings(reader, kBeamCountIndex + 1, n, "reading", &pending->readings)) return problem;
  if (auto problem = ReadReadings(reader, remission_count_index + 1, m, "remission", &pending->remissions)) {
    return problem;
  }
  if (robot_laser) {
    if (!reader.Pose(poses_index, "laser_", &laser.laser_pose) || !reader.Pose(poses_index + 3, "robot_", &laser.odometry)) {
      return reader.problem();
    }
    const char* extra[] = {"tv", "rv", "forward_safety_dist", "side_safety_dist", "turn_axis"};
    for (std::size_t i = 0; i < 5; ++i) {
      double value = 0.0;
      if (!reader.Real(poses_index + 6 + i, extra[i], &value)) return reader.problem();
    }
    laser.has_poses = true;
  }
  if (!ReadStamp(reader, fields, stamp_index, &laser.stamp)) return reader.problem();
  laser.scan.angle_min = static_cast<float>(start_angle);
  laser.scan.angle_increment = static_cast<float>(resolution);
  return std::nullopt;
}

// ODOM x y theta tv rv accel timestamp [host logger_timestamp].
std::optional<Problem> ParseOdom(const Fields& fields, CarmenOdometry* odometry) {
  LineReader reader(fields, "ODOM");
  if (auto problem = CheckLayout(fields, "ODOM", 7, 1, std::nullopt)) return problem;
  double accel = 0.0;
  if (!reader.Pose(1, "", &odometry->pose) || !reader.Real(4, "tv", &odometry->translational_velocity) ||
      !reader.Real(5, "rv", &odometry->rotational_velocity) || !reader.Real(6, "accel", &accel) ||
      !ReadStamp(reader, fields, 7, &odometry->stamp)) {
    return reader.problem();
  }
  return std::nullopt;
}

// TRUEPOS true_x true_y true_theta odom_x odom_y odom_theta timestamp [host logger_timestamp].
std::optional<Problem> ParseTruePos(const Fields& fields, CarmenTruePose* true_pose) {
  LineReader reader(fields, "TRUEPOS");
  if (auto problem = CheckLayout(fields, "TRUEPOS", 7, 1, std::nullopt)) return problem;
  if (!reader.Pose(1, "true_", &true_pose->true_pose) || !reader.Pose(4, "odom_", &true_pose->odometry) ||
      !ReadStamp(reader, fields, 7, &true_pose->stamp)) {
    return reader.problem();
  }
  return std::nullopt;
}

// Parses "RAWLASER3" -> 3; 0 when `name` is not `prefix` followed by one digit 1..4.
int LaserNumber(std::string_view name, std::string_view prefix) {
  if (name.size() != prefix.size() + 1 || name.substr(0, prefix.size()) != prefix) return 0;
  const char digit = name.back();
  return digit >= '1' && digit <= '4' ? digit - '0' : 0;
}

}  // namespace

BeamGeometry CarmenBeamGeometry(std::size_t n) {
  if (n == 0) throw std::invalid_argument("CarmenBeamGeometry: a scan needs at least one beam");
  BeamGeometry geometry;
  geometry.angle_min = -M_PI / 2.0;
  // Odd n spans the closed half circle [-90, +90] deg; even n the half-open [-90, +90).
  geometry.angle_increment = (n % 2 == 1) ? (n == 1 ? 0.0 : M_PI / static_cast<double>(n - 1))
                                          : M_PI / static_cast<double>(n);
  return geometry;
}

std::optional<std::string> CarmenLog::Param(const std::string& name) const {
  for (auto it = params.rbegin(); it != params.rend(); ++it) {
    if (it->name == name) return it->value;
  }
  return std::nullopt;
}

std::optional<double> CarmenLog::NumericParam(const std::string& name) const {
  for (auto it = params.rbegin(); it != params.rend(); ++it) {
    if (it->name != name) continue;
    double value = 0.0;
    if (ParseReal(it->value, &value) != FieldParse::kOk) {
      throw std::invalid_argument("line " + std::to_string(it->line) + ": PARAM " + name + " is " +
                                  QuoteField(it->value) + ", not a number");
    }
    return value;
  }
  return std::nullopt;
}

CarmenLog ReadCarmenLog(std::istream& in, const CarmenReadOptions& options) {
  CarmenLog log;
  CarmenSummary& summary = log.summary;
  // Validates the override and the detection options before reading anything.
  ChooseNoReturnCap(ReadingHistogram(), options.max_range, options.cap_detection);

  std::vector<PendingLaser> pending;
  std::string line;
  std::size_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    const Fields fields = SplitFields(line);
    if (fields.empty()) {
      ++summary.blank_lines;
      continue;
    }
    if (fields[0].front() == '#') {
      ++summary.comment_lines;
      continue;
    }
    if (in.eof()) {
      // The last line has no newline: the log was cut off while it was written or copied, and a
      // line cut inside its last field (the timestamp) can still have a valid layout.
      summary.skipped.Add(number, LineProblem::kTruncated,
                          "the last line has no newline: the log was cut off there, and its last field may be cut short");
      continue;
    }
    const std::string_view name = fields[0];
    std::optional<Problem> problem;
    bool recognised = true;
    if (name == "ODOM") {
      CarmenOdometry odometry;
      odometry.line = number;
      problem = ParseOdom(fields, &odometry);
      if (!problem) log.odometry.push_back(odometry);
    } else if (name == "TRUEPOS") {
      CarmenTruePose true_pose;
      true_pose.line = number;
      problem = ParseTruePos(fields, &true_pose);
      if (!problem) log.true_poses.push_back(true_pose);
    } else if (name == "PARAM") {
      if (fields.size() < 3) {
        problem = Problem{LineProblem::kTruncated, "PARAM is truncated: it needs a name and a value"};
      } else {
        log.params.push_back({number, std::string(fields[1]), std::string(fields[2])});
      }
    } else if (name == "FLASER" || name == "RLASER" || LaserNumber(name, "RAWLASER") != 0 ||
               (LaserNumber(name, "ROBOTLASER") == 1 || LaserNumber(name, "ROBOTLASER") == 2)) {
      PendingLaser laser;
      laser.laser.line = number;
      laser.laser.type_name = std::string(name);
      if (name == "FLASER" || name == "RLASER") {
        problem = ParseOldLaser(fields, options.max_beams, &laser);
      } else {
        const bool robot = LaserNumber(name, "ROBOTLASER") != 0;
        const int laser_number = robot ? LaserNumber(name, "ROBOTLASER") : LaserNumber(name, "RAWLASER");
        problem = ParseNewLaser(fields, robot, laser_number, options.max_beams, &laser);
      }
      if (!problem) pending.push_back(std::move(laser));
    } else if (IsMessageName(name)) {
      recognised = false;
      ++summary.unused_types[std::string(name)];
    } else {
      recognised = false;
      problem = Problem{LineProblem::kUnknownLine,
                        "not a CARMEN message: the first field " + QuoteField(name) + " is not a message name"};
    }
    if (problem) {
      summary.skipped.Add(number, problem->kind, problem->what);
    } else if (recognised) {
      ++summary.records[std::string(name)];
    }
  }
  if (in.bad()) throw CarmenIoError("CARMEN: reading the log failed (stream error) after line " + std::to_string(number));
  summary.lines_read = number;

  // The cap of FLASER/RLASER lines comes from their readings; lines that state max_range use it.
  ReadingHistogram histogram;
  for (const PendingLaser& laser : pending) {
    for (double reading : laser.readings) {
      if (laser.laser.max_range_field <= 0.0) histogram.Add(reading);
      if (reading > summary.largest_reading) summary.largest_reading = reading;
    }
  }
  for (const PendingLaser& laser : pending) {
    for (double reading : laser.readings) summary.largest_reading_count += reading == summary.largest_reading;
  }
  summary.cap = ChooseNoReturnCap(histogram, options.max_range, options.cap_detection);

  log.lasers.reserve(pending.size());
  for (PendingLaser& entry : pending) {
    CarmenLaser laser = std::move(entry.laser);
    NoReturnCap cap = summary.cap;
    if (cap.source != CapSource::kOverride && laser.max_range_field > 0.0) {
      cap.source = CapSource::kDetected;
      cap.value = laser.max_range_field;
    }
    LaserScan& scan = laser.scan;
    scan.stamp = laser.stamp;
    scan.range_min = 0.0f;
    scan.range_max = static_cast<float>(cap.active() ? cap.value : summary.largest_reading);
    scan.ranges.resize(entry.readings.size());
    for (std::size_t i = 0; i < entry.readings.size(); ++i) {
      scan.ranges[i] = ApplyNoReturnCap(entry.readings[i], cap);
      laser.no_return_beams += std::isinf(scan.ranges[i]);
    }
    if (entry.remissions.size() == entry.readings.size()) {
      scan.intensities.assign(entry.remissions.begin(), entry.remissions.end());
    }
    summary.no_return_beams += laser.no_return_beams;
    log.lasers.push_back(std::move(laser));
  }
  return log;
}

CarmenLog ReadCarmenLogFile(const std::string& path, const CarmenReadOptions& options) {
  std::ifstream in(path);
  if (!in) throw CarmenIoError("CARMEN: cannot open '" + path + "'");
  try {
    return ReadCarmenLog(in, options);
  } catch (const CarmenIoError& error) {
    throw CarmenIoError(std::string(error.what()) + " (file '" + path + "')");
  }
}

}  // namespace sar_slam::core
