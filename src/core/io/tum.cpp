#include "sar_slam/core/io/tum.h"

#include "sar_slam/core/io/text_fields.h"

#include <Eigen/Geometry>

#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <istream>
#include <ostream>
#include <sstream>
#include <string_view>

namespace sar_slam::core {
namespace {

constexpr std::size_t kTumFields = 8;

// Shortest fixed-notation decimal that std::from_chars reads back to the same double; "-0" is
// written as "0" (a zero yaw gives qz = -0.0 after sin(-0.0), which is the same rotation).
std::string FormatNumber(double value) {
  std::array<char, 400> buffer{};  // fixed notation of DBL_MAX has 309 digits
  const auto [end, error] =
      std::to_chars(buffer.data(), buffer.data() + buffer.size(), value + 0.0, std::chars_format::fixed);
  if (error != std::errc()) return std::to_string(value);  // unreachable: the buffer fits any double
  return std::string(buffer.data(), end);
}

bool IsFinite(const StampedPose2D& pose) {
  return std::isfinite(pose.stamp) && std::isfinite(pose.pose.x) && std::isfinite(pose.pose.y) &&
         std::isfinite(pose.pose.theta);
}

constexpr std::array<const char*, kTumFields> kFieldNames = {"stamp", "x", "y", "z", "qx", "qy", "qz", "qw"};

}  // namespace

std::string FormatTumLine(const StampedPose2D& pose) {
  // Rotation by theta about z: q = (0, 0, sin(theta/2), cos(theta/2)); qw >= 0 for theta in (-pi, pi].
  const double half = 0.5 * pose.pose.theta;
  std::string line = FormatNumber(pose.stamp);
  for (double value : {pose.pose.x, pose.pose.y, 0.0, 0.0, 0.0, std::sin(half), std::cos(half)}) {
    line += ' ';
    line += FormatNumber(value);
  }
  return line;
}

void WriteTum(std::ostream& out, const Trajectory2D& poses) {
  for (std::size_t i = 0; i < poses.size(); ++i) {
    if (!IsFinite(poses[i])) {
      std::ostringstream message;
      message << "TUM: pose " << i << " (stamp " << poses[i].stamp << ", " << poses[i].pose
              << ") is not finite; nothing was written";
      throw TumIoError(message.str());
    }
  }
  out << "# stamp x y z qx qy qz qw\n";
  for (const StampedPose2D& pose : poses) out << FormatTumLine(pose) << '\n';
  out.flush();
  if (!out) throw TumIoError("TUM: writing the trajectory failed (stream error)");
}

void WriteTumFile(const std::string& path, const Trajectory2D& poses) {
  std::ofstream out(path, std::ios::out | std::ios::trunc);
  if (!out) throw TumIoError("TUM: cannot create '" + path + "'");
  try {
    WriteTum(out, poses);
  } catch (const TumIoError& error) {
    throw TumIoError(std::string(error.what()) + " (file '" + path + "')");
  }
}

TumReadResult ReadTum(std::istream& in) {
  TumReadResult result;
  std::string line;
  std::size_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    // A '#' starts a comment, on a line of its own or after a pose (evo and the TUM tools write
    // header comments; hand-edited files annotate poses).
    const std::size_t hash = line.find('#');
    const bool commented = hash != std::string::npos;
    if (commented) line.erase(hash);
    const std::vector<std::string_view> fields = SplitFields(line);
    if (fields.empty() && commented) {
      ++result.comment_lines;
      continue;
    }
    if (fields.empty()) {
      ++result.blank_lines;
      continue;
    }
    const auto report = [&](const std::string& what) {
      result.errors.push_back({number, "line " + std::to_string(number) + ": " + what});
    };
    if (fields.size() != kTumFields) {
      report("expected 8 fields (stamp x y z qx qy qz qw), found " + std::to_string(fields.size()));
      continue;
    }
    std::array<double, kTumFields> values{};
    std::size_t bad = kTumFields;
    for (std::size_t f = 0; f < kTumFields && bad == kTumFields; ++f) {
      if (ParseReal(fields[f], &values[f]) != FieldParse::kOk) bad = f;
    }
    if (bad != kTumFields) {
      report(std::string("field ") + kFieldNames[bad] + " '" + std::string(fields[bad]) +
             "' is not a finite number");
      continue;
    }
    Eigen::Quaterniond q(values[7], values[4], values[5], values[6]);
    const double norm = q.norm();
    if (std::abs(norm - 1.0) > kTumQuaternionNormTolerance) {
      report("quaternion (qx qy qz qw) has norm " + FormatNumber(norm) + ", not 1");
      continue;
    }
    q.coeffs() /= norm;
    result.poses.emplace_back(values[0], Pose2D(values[1], values[2], YawFromQuaternion(q)));
  }
  return result;
}

TumReadResult ReadTumFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw TumIoError("TUM: cannot open '" + path + "'");
  return ReadTum(in);
}

}  // namespace sar_slam::core
