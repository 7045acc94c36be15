#include "sar_slam/ros/dataset_conversion.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>

namespace sar_slam::ros_bridge {
namespace {

constexpr char kGeometryChanged[] = "beam count or angles differ from the first scan of the topic";

// The first scan of each topic fixes its geometry (sensor_msgs/LaserScan consumers assume one).
class GeometryGate {
 public:
  bool Accepts(const std::string& topic, const core::LaserScan& scan) {
    const Geometry geometry{scan.ranges.size(), scan.angle_min, scan.angle_increment};
    const auto [it, inserted] = first_.emplace(topic, geometry);
    return inserted || it->second == geometry;
  }

 private:
  struct Geometry {
    std::size_t beams;
    float angle_min;
    float angle_increment;
    bool operator==(const Geometry& other) const {
      return beams == other.beams && angle_min == other.angle_min && angle_increment == other.angle_increment;
    }
  };
  std::map<std::string, Geometry> first_;
};

std::string Number(double value) {
  std::ostringstream text;
  text << value;
  return text.str();
}

// Writes one scan and, when given, the odometry at its stamp; the odometry is written only when
// the scan was, so every scan in the bag has its pose at exactly its stamp.
void WriteScanAndOdometry(BagWriter& writer, GeometryGate& gate, const std::string& topic, core::LaserScan scan,
                          std::size_t line, const std::optional<core::Pose2D>& odometry, ConversionReport* report) {
  const auto skip = [&](const std::string& reason) {
    ++report->skipped_scans[reason];
    report->skipped_scan_lines.push_back({line, reason});
  };
  if (!gate.Accepts(topic, scan)) {
    skip(kGeometryChanged);
    return;
  }
  const WriteResult scan_result = writer.WriteScan(scan, topic);
  if (scan_result != WriteResult::kWritten) {
    skip(WriteResultName(scan_result));
    return;
  }
  ++report->scans_written;
  if (!odometry) return;
  const WriteResult odometry_result = writer.WriteOdometry(scan.stamp, *odometry);
  if (odometry_result == WriteResult::kWritten) {
    ++report->odometry_written;
  } else {
    ++report->skipped_odometry[WriteResultName(odometry_result)];
  }
}

}  // namespace

ConversionReport ConvertCarmenLog(const core::CarmenLog& log, BagWriter& writer,
                                  const CarmenConversionOptions& options) {
  ConversionReport report;
  const BagWriterOptions& names = writer.options();
  const auto uses = [&](int number) {
    return std::any_of(log.lasers.begin(), log.lasers.end(),
                       [number](const core::CarmenLaser& laser) { return laser.laser_number == number; });
  };
  if (uses(1)) {
    const std::optional<double> offset = log.NumericParam("robot_frontlaser_offset");
    report.notes.push_back(offset ? names.base_frame + " -> " + names.laser_frame + ": x = " + Number(*offset) +
                                        " m (PARAM robot_frontlaser_offset)"
                                  : "no PARAM robot_frontlaser_offset: the laser is taken at the base origin");
    writer.SetLaserMount(core::Pose2D(offset.value_or(0.0), 0.0, 0.0));
  }
  if (uses(2)) {
    const std::optional<double> offset = log.NumericParam("robot_rearlaser_offset");
    report.notes.push_back(offset ? names.base_frame + " -> " + options.rear_laser_frame + ": x = -" + Number(*offset) +
                                        " m, yaw pi (PARAM robot_rearlaser_offset)"
                                  : "no PARAM robot_rearlaser_offset: the rear laser is taken at the base origin, "
                                    "facing backwards");
    // CARMEN's localize: rear laser at offset * (cos(theta + pi), sin(theta + pi)), facing backwards.
    writer.AddStaticTransform(names.base_frame, options.rear_laser_frame, core::Pose2D(-offset.value_or(0.0), 0.0, M_PI));
  }

  // Which laser lines carry odometry decides where the odometry comes from.
  std::map<std::string, std::size_t> odometry_carriers;
  for (const core::CarmenLaser& laser : log.lasers) {
    if (laser.has_poses && laser.laser_number <= 2) ++odometry_carriers[laser.type_name];
  }
  const bool laser_odometry = !odometry_carriers.empty();
  if (laser_odometry) {
    for (const auto& [type, count] : odometry_carriers) {
      report.odometry_source += (report.odometry_source.empty() ? "" : " + ") + type;
    }
    report.odometry_source += " odometry fields";
    if (!log.odometry.empty()) {
      // What the ODOM lines hold, for the reader of the summary: a corrected log's are dense, jump,
      // and carry a zero-stamped copy of each scan's pose.
      std::size_t zero = 0;
      std::size_t duplicate = 0;
      std::size_t backwards = 0;
      double newest = 0.0;
      for (const core::CarmenOdometry& odometry : log.odometry) {
        if (odometry.stamp == 0.0) {
          ++zero;
        } else if (odometry.stamp == newest) {
          ++duplicate;
        } else if (odometry.stamp < newest) {
          ++backwards;
        }
        newest = std::max(newest, odometry.stamp);
      }
      report.notes.push_back(std::to_string(log.odometry.size()) + " ODOM lines not used (" + std::to_string(zero) +
                             " zero-stamped, " + std::to_string(duplicate) + " duplicate, " +
                             std::to_string(backwards) + " backwards stamps): the laser lines carry their own odometry");
    }
  } else {
    report.odometry_source = log.odometry.empty() ? "none (no odometry in the log)" : "ODOM lines";
  }

  // Everything in file order, so the bag is written in the order the robot logged it.
  enum class Kind { kLaser, kOdometry, kTruePose };
  struct Event {
    std::size_t line;
    Kind kind;
    std::size_t index;
  };
  std::vector<Event> events;
  events.reserve(log.lasers.size() + log.odometry.size() + log.true_poses.size());
  for (std::size_t i = 0; i < log.lasers.size(); ++i) events.push_back({log.lasers[i].line, Kind::kLaser, i});
  if (!laser_odometry) {
    for (std::size_t i = 0; i < log.odometry.size(); ++i) events.push_back({log.odometry[i].line, Kind::kOdometry, i});
  }
  for (std::size_t i = 0; i < log.true_poses.size(); ++i) {
    events.push_back({log.true_poses[i].line, Kind::kTruePose, i});
  }
  std::sort(events.begin(), events.end(), [](const Event& a, const Event& b) { return a.line < b.line; });

  GeometryGate gate;
  for (const Event& event : events) {
    switch (event.kind) {
      case Kind::kLaser: {
        const core::CarmenLaser& laser = log.lasers[event.index];
        if (laser.laser_number > 2) {
          const std::string reason = "laser " + std::to_string(laser.laser_number) + " has no mount in CARMEN's parameters";
          ++report.skipped_scans[reason];
          report.skipped_scan_lines.push_back({laser.line, reason});
          break;
        }
        const bool front = laser.laser_number == 1;
        core::LaserScan scan = laser.scan;
        scan.frame_id = front ? names.laser_frame : options.rear_laser_frame;
        std::optional<core::Pose2D> odometry;
        if (laser_odometry && laser.has_poses) odometry = laser.odometry;
        WriteScanAndOdometry(writer, gate, front ? names.scan_topic : options.rear_scan_topic, std::move(scan),
                             laser.line, odometry, &report);
        break;
      }
      case Kind::kOdometry: {
        const core::CarmenOdometry& odometry = log.odometry[event.index];
        if (odometry.stamp == 0.0) {
          ++report.skipped_odometry["zero stamp"];
          break;
        }
        const WriteResult result =
            writer.WriteOdometry(odometry.stamp, odometry.pose,
                                 Eigen::Vector3d(odometry.translational_velocity, 0.0, odometry.rotational_velocity));
        if (result == WriteResult::kWritten) {
          ++report.odometry_written;
        } else {
          ++report.skipped_odometry[WriteResultName(result)];
        }
        break;
      }
      case Kind::kTruePose: {
        const core::CarmenTruePose& truth = log.true_poses[event.index];
        const WriteResult result = writer.WriteGroundTruth(truth.stamp, truth.true_pose);
        if (result == WriteResult::kWritten) {
          ++report.ground_truth_written;
        } else {
          ++report.skipped_ground_truth[WriteResultName(result)];
        }
        break;
      }
    }
  }
  if (log.summary.cap.active()) {
    report.notes.push_back("readings at or above " + Number(log.summary.cap.value) + " m are no-returns (+inf)");
  }
  return report;
}

ConversionReport ConvertOdometryScanLog(const core::OdometryScanLog& log, BagWriter& writer) {
  ConversionReport report;
  report.odometry_source = "odometry of each scan line";
  writer.SetLaserMount(log.laser_mount);
  GeometryGate gate;
  for (const core::OdometryScan& entry : log.scans) {
    core::LaserScan scan = entry.scan;
    scan.frame_id = writer.options().laser_frame;
    WriteScanAndOdometry(writer, gate, writer.options().scan_topic, std::move(scan), entry.line, entry.odometry,
                         &report);
  }
  return report;
}

namespace {

std::string Counts(const std::map<std::string, std::size_t>& counts) {
  if (counts.empty()) return "none";
  std::size_t total = 0;
  std::string text;
  for (const auto& [reason, count] : counts) {
    total += count;
    text += (text.empty() ? "" : ", ") + std::to_string(count) + " " + reason;
  }
  return std::to_string(total) + " (" + text + ")";
}

}  // namespace

std::string FormatConversionReport(const ConversionReport& report, const BagWriter& writer, std::size_t max_listed) {
  std::ostringstream out;
  std::string written;
  for (const auto& [topic, stats] : writer.stats()) {
    if (stats.written > 0) written += (written.empty() ? "" : ", ") + topic + " " + std::to_string(stats.written);
  }
  out << "  messages written   " << (written.empty() ? "none" : written) << "\n";
  out << "  scans written      " << report.scans_written << "\n";
  out << "  skipped scans      " << Counts(report.skipped_scans) << "\n";
  const std::size_t listed = std::min(max_listed, report.skipped_scan_lines.size());
  for (std::size_t i = 0; i < listed; ++i) {
    out << "                     line " << report.skipped_scan_lines[i].line << ": "
        << report.skipped_scan_lines[i].reason << "\n";
  }
  if (listed < report.skipped_scan_lines.size()) {
    out << "                     ... and " << report.skipped_scan_lines.size() - listed << " more\n";
  }
  out << "  odometry source    " << report.odometry_source << "\n";
  out << "  odometry written   " << report.odometry_written << "\n";
  out << "  skipped odometry   " << Counts(report.skipped_odometry) << "\n";
  if (report.ground_truth_written > 0 || !report.skipped_ground_truth.empty()) {
    out << "  ground truth       " << report.ground_truth_written << " written, skipped "
        << Counts(report.skipped_ground_truth) << "\n";
  }
  for (const std::string& note : report.notes) out << "  note               " << note << "\n";
  return out.str();
}

}  // namespace sar_slam::ros_bridge
