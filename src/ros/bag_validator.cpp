#include "sar_slam/ros/bag_validator.h"

#include "sar_slam/core/sensors/scan_gate.h"

#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2_msgs/TFMessage.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <set>
#include <sstream>
#include <tuple>

namespace sar_slam::ros_bridge {
namespace {

constexpr char kLaserScanType[] = "sensor_msgs/LaserScan";
constexpr char kOdometryType[] = "nav_msgs/Odometry";
constexpr char kTfType[] = "tf2_msgs/TFMessage";
// Listed per topic before "... and N more".
constexpr std::size_t kMaxListed = 5;
// A moving transform may end this long (s) before the last scan, or start after the first,
// before the scans it leaves out are worth a warning (one odometry period or so).
constexpr double kTfCoverageSlack = 1.0;

std::string Plain(double value) {
  std::ostringstream text;
  text << value;
  return text.str();
}

std::string Seconds(double value) {
  std::ostringstream text;
  text << std::fixed << std::setprecision(6) << value;
  return text.str();
}

// The stamps of one stream, for monotonicity and gaps.
class StampSeries {
 public:
  // Returns "" or the reason the stamp is out of order.
  std::string Add(double stamp) {
    std::string problem;
    if (!stamps_.empty()) {
      if (stamp < stamps_.back()) problem = "goes backwards";
      if (stamp == stamps_.back()) problem = "repeats";
    }
    stamps_.push_back(stamp);
    return problem;
  }
  const std::vector<double>& stamps() const { return stamps_; }

 private:
  std::vector<double> stamps_;
};

struct TopicState {
  TopicSummary summary;
  StampSeries series;
  std::size_t listed = 0;  // stamp problems listed so far
  // LaserScan geometry of the first scan.
  float angle_min = 0.0f;
  float angle_increment = 0.0f;
  std::set<std::string> frames;
  std::size_t geometry_changes = 0;
  std::size_t header_problems = 0;
  std::size_t angle_max_mismatches = 0;
  std::string child_frame_id;  // Odometry
  std::size_t child_frame_changes = 0;
  std::size_t bad_poses = 0;
  std::size_t non_finite = 0;  // tf: transforms with NaN or inf
  std::size_t jumps = 0;       // tf: steps no robot drives
};

class Validator {
 public:
  explicit Validator(const BagValidateOptions& options) : options_(options) {}

  void Read(const rosbag::MessageInstance& message) {
    const std::string& topic = message.getTopic();
    TopicState& state = topics_[topic];
    state.summary.topic = topic;
    state.summary.type = message.getDataType();
    ++state.summary.messages;
    if (state.summary.type == kLaserScanType) {
      const auto scan = message.instantiate<sensor_msgs::LaserScan>();
      if (scan) ReadScan(state, *scan);
    } else if (state.summary.type == kOdometryType) {
      const auto odometry = message.instantiate<nav_msgs::Odometry>();
      if (odometry) ReadOdometry(state, *odometry);
    } else if (state.summary.type == kTfType) {
      const auto tf = message.instantiate<tf2_msgs::TFMessage>();
      if (tf) ReadTf(state, *tf, IsStatic(message));
    } else {
      AddStamp(state, message.getTime().toSec());
    }
  }

  BagReport Finish(const std::string& path) {
    BagReport report;
    report.path = path;
    bool any_scan = false;
    bool any_odometry = false;
    for (auto& [topic, state] : topics_) {
      Summarize(state);
      if (state.summary.type == kLaserScanType) any_scan = true;
      if (state.summary.type == kOdometryType) any_odometry = true;
      report.topics.push_back(state.summary);
    }
    if (!any_scan) Error("", "no sensor_msgs/LaserScan topic: nothing to map with");
    if (!any_odometry) Warn("", "no nav_msgs/Odometry topic");
    CheckTfTree();
    if (any_scan) CheckScanFramesReachOdometry();
    if (any_scan) CheckTfCoversTheScans();
    report.parent = parent_;
    report.findings = std::move(findings_);
    return report;
  }

 private:
  static bool IsStatic(const rosbag::MessageInstance& message) {
    if (message.getTopic() == "/tf_static") return true;
    const auto header = message.getConnectionHeader();
    if (!header) return false;
    const auto latching = header->find("latching");
    return latching != header->end() && latching->second == "1";
  }

  void Error(const std::string& topic, const std::string& message) {
    findings_.push_back({Severity::kError, topic, message});
  }
  void Warn(const std::string& topic, const std::string& message) {
    findings_.push_back({Severity::kWarning, topic, message});
  }

  void AddStamp(TopicState& state, double stamp) {
    const std::string problem = state.series.Add(stamp);
    if (problem.empty()) return;
    if (problem == "goes backwards") {
      ++state.summary.backwards;
    } else {
      ++state.summary.duplicates;
    }
    if (state.listed++ < kMaxListed) {
      const double previous = state.series.stamps()[state.series.stamps().size() - 2];
      Error(state.summary.topic, "message " + std::to_string(state.summary.messages) + ": stamp " + Seconds(stamp) +
                                     " " + problem + " (previous " + Seconds(previous) + ")");
    }
  }

  void CheckFrame(TopicState& state, const std::string& frame, const char* what) {
    if (state.frames.insert(frame).second) {
      if (state.frames.size() == 2) Warn(state.summary.topic, std::string(what) + " changes: now '" + frame + "'");
      if (frame.empty()) Warn(state.summary.topic, std::string(what) + " is empty");
      if (!frame.empty() && frame[0] == '/') {
        Warn(state.summary.topic, std::string(what) + " '" + frame + "' starts with '/', which tf2 refuses");
      }
    }
    if (state.summary.frame_id.empty() && state.summary.messages == 1) state.summary.frame_id = frame;
  }

  void ReadScan(TopicState& state, const sensor_msgs::LaserScan& scan) {
    AddStamp(state, scan.header.stamp.toSec());
    CheckFrame(state, scan.header.frame_id, "frame_id");
    scan_frames_[state.summary.topic] = scan.header.frame_id;
    const std::string at = "scan " + std::to_string(state.summary.messages) + " (stamp " +
                           Seconds(scan.header.stamp.toSec()) + ")";
    if (!state.summary.beams) {
      state.summary.beams = scan.ranges.size();
      state.angle_min = scan.angle_min;
      state.angle_increment = scan.angle_increment;
    } else if (scan.ranges.size() != *state.summary.beams || scan.angle_min != state.angle_min ||
               scan.angle_increment != state.angle_increment) {
      if (state.geometry_changes++ < kMaxListed) {
        Error(state.summary.topic, at + " has " + std::to_string(scan.ranges.size()) + " beams from " +
                                       std::to_string(scan.angle_min) + " rad by " +
                                       std::to_string(scan.angle_increment) + "; the first scan had " +
                                       std::to_string(*state.summary.beams) + " from " +
                                       std::to_string(state.angle_min) + " by " +
                                       std::to_string(state.angle_increment));
      }
    }
    std::string header_problem;
    if (scan.ranges.empty()) header_problem = "has no ranges";
    if (!(scan.angle_increment > 0.0f) && scan.ranges.size() > 1) header_problem = "has a non-positive angle_increment";
    if (!(scan.range_min < scan.range_max)) header_problem = "has range_min >= range_max";
    if (!scan.intensities.empty() && scan.intensities.size() != scan.ranges.size()) {
      header_problem = "has " + std::to_string(scan.intensities.size()) + " intensities for " +
                       std::to_string(scan.ranges.size()) + " ranges";
    }
    if (!header_problem.empty() && state.header_problems++ < kMaxListed) Error(state.summary.topic, at + " " + header_problem);
    if (!scan.ranges.empty()) {
      const double implied = static_cast<double>(scan.angle_min) +
                             static_cast<double>(scan.ranges.size() - 1) * static_cast<double>(scan.angle_increment);
      if (std::abs(implied - static_cast<double>(scan.angle_max)) > 1e-4 && state.angle_max_mismatches++ == 0) {
        Warn(state.summary.topic, at + ": angle_max " + std::to_string(scan.angle_max) + " differs from angle_min + (n-1) " +
                                      "increment = " + std::to_string(implied));
      }
    }
  }

  void ReadOdometry(TopicState& state, const nav_msgs::Odometry& odometry) {
    AddStamp(state, odometry.header.stamp.toSec());
    CheckFrame(state, odometry.header.frame_id, "frame_id");
    if (state.summary.messages == 1) {
      state.child_frame_id = odometry.child_frame_id;
      odometry_frames_.insert(odometry.header.frame_id);
    } else if (odometry.child_frame_id != state.child_frame_id && state.child_frame_changes++ == 0) {
      Warn(state.summary.topic, "child_frame_id changes from '" + state.child_frame_id + "' to '" +
                                    odometry.child_frame_id + "'");
    }
    const auto& p = odometry.pose.pose;
    if (!(std::isfinite(p.position.x) && std::isfinite(p.position.y) && std::isfinite(p.orientation.z) &&
          std::isfinite(p.orientation.w)) &&
        state.bad_poses++ < kMaxListed) {
      Error(state.summary.topic, "odometry " + std::to_string(state.summary.messages) + " has a non-finite pose");
    }
  }

  void ReadTf(TopicState& state, const tf2_msgs::TFMessage& tf, bool is_static) {
    const double bag_stamp = tf.transforms.empty() ? 0.0 : tf.transforms.front().header.stamp.toSec();
    // The topic's own series only measures rate and gaps; order is checked per frame pair.
    state.series.Add(bag_stamp);
    any_tf_ = true;
    for (const geometry_msgs::TransformStamped& transform : tf.transforms) {
      const std::string& parent = transform.header.frame_id;
      const std::string& child = transform.child_frame_id;
      if (parent.empty() || child.empty()) {
        Error(state.summary.topic, "a transform has an empty frame name");
        continue;
      }
      if (!options_.allow_map_frame && (parent == options_.map_frame || child == options_.map_frame) &&
          map_reported_++ == 0) {
        Error(state.summary.topic, "tf holds the '" + options_.map_frame + "' frame (" + parent + " -> " + child +
                                       "): a mapping input must not carry the correction SLAM is to produce");
      }
      const auto [it, inserted] = parent_.emplace(child, parent);
      if (!inserted && it->second != parent && two_parents_.insert(child).second) {
        Error(state.summary.topic, "frame '" + child + "' has two parents: '" + it->second + "' and '" + parent + "'");
      }
      const geometry_msgs::Vector3& t = transform.transform.translation;
      const geometry_msgs::Quaternion& q = transform.transform.rotation;
      if (!std::isfinite(t.x) || !std::isfinite(t.y) || !std::isfinite(t.z) || !std::isfinite(q.x) ||
          !std::isfinite(q.y) || !std::isfinite(q.z) || !std::isfinite(q.w)) {
        if (state.non_finite++ < kMaxListed) {
          Error(state.summary.topic, parent + " -> " + child + " at " + Seconds(transform.header.stamp.toSec()) +
                                         " is not finite (NaN or inf): tf2 refuses it, and a scan there has no pose");
        }
        continue;
      }
      if (is_static) continue;
      const std::string edge = parent + " -> " + child;
      StampSeries& series = edges_[edge];
      const double stamp = transform.header.stamp.toSec();
      CheckJump(state, edge, stamp, t);
      const std::string problem = series.Add(stamp);
      if (problem.empty()) continue;
      if (problem == "goes backwards") {
        ++state.summary.backwards;
      } else {
        ++state.summary.duplicates;
      }
      if (state.listed++ < kMaxListed) {
        Error(state.summary.topic, parent + " -> " + child + " at " + Seconds(stamp) + " " + problem +
                                       " (previous " + Seconds(series.stamps()[series.stamps().size() - 2]) + ")");
      }
    }
  }

  // A step of a moving transform no robot drives (ScanGate's jump: more than kMaxOdometryStep and
  // than kMaxOdometrySpeed allow): mapping drops the scans there and bridges it.
  void CheckJump(TopicState& state, const std::string& edge, double stamp, const geometry_msgs::Vector3& t) {
    const auto last = last_translation_.find(edge);
    if (last != last_translation_.end()) {
      const auto& [last_stamp, x, y] = last->second;
      const double step = std::hypot(t.x - x, t.y - y);
      if (core::IsOdometryJump(step, std::abs(stamp - last_stamp)) && state.jumps++ < kMaxListed) {
        Warn(state.summary.topic, edge + " jumps " + Plain(step) + " m at " + Seconds(stamp) + " (from " +
                                      Seconds(last_stamp) + "): the mappers drop the scans there as odometry_jump");
      }
    }
    last_translation_[edge] = {stamp, t.x, t.y};
  }

  // Scans outside the time a moving transform covers cannot be placed: the mappers interpolate
  // odometry and never extrapolate it.
  void CheckTfCoversTheScans() {
    double first_scan = std::numeric_limits<double>::infinity(), last_scan = -first_scan;
    for (const auto& [topic, state] : topics_) {
      if (state.summary.type != kLaserScanType || state.series.stamps().empty()) continue;
      first_scan = std::min(first_scan, state.summary.first_stamp);
      last_scan = std::max(last_scan, state.summary.last_stamp);
    }
    if (!std::isfinite(first_scan)) return;
    for (const auto& [edge, series] : edges_) {
      const std::vector<double>& stamps = series.stamps();
      if (stamps.empty()) continue;
      const double first = *std::min_element(stamps.begin(), stamps.end());
      const double last = *std::max_element(stamps.begin(), stamps.end());
      if (last < last_scan - kTfCoverageSlack) {
        Warn("", edge + " ends at " + Seconds(last) + ", " + Seconds(last_scan - last) +
                     " s before the last scan: the scans after it have no odometry and are dropped");
      }
      if (first > first_scan + kTfCoverageSlack) {
        Warn("", edge + " starts at " + Seconds(first) + ", " + Seconds(first - first_scan) +
                     " s after the first scan: the scans before it have no odometry and are dropped");
      }
    }
  }

  void Summarize(TopicState& state) {
    TopicSummary& summary = state.summary;
    const std::vector<double>& stamps = state.series.stamps();
    if (stamps.empty()) return;
    summary.first_stamp = *std::min_element(stamps.begin(), stamps.end());
    summary.last_stamp = *std::max_element(stamps.begin(), stamps.end());
    if (stamps.size() < 2 || summary.topic == "/tf_static") return;
    std::vector<double> periods;
    periods.reserve(stamps.size() - 1);
    for (std::size_t i = 1; i < stamps.size(); ++i) {
      const double period = stamps[i] - stamps[i - 1];
      periods.push_back(period);
      if (period > summary.max_gap) {
        summary.max_gap = period;
        summary.max_gap_at = stamps[i];
      }
    }
    std::vector<double> sorted = periods;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
    summary.median_period = sorted[sorted.size() / 2];
    if (summary.median_period <= 0.0) return;
    const double limit = options_.gap_factor * summary.median_period;
    std::size_t gaps = 0;
    for (double period : periods) gaps += period > limit;
    if (gaps > 0) {
      Warn(summary.topic, std::to_string(gaps) + " gap(s) longer than " + Seconds(limit) + " s (" +
                              Plain(options_.gap_factor) + " x the median period " +
                              Seconds(summary.median_period) + " s); the longest is " + Seconds(summary.max_gap) +
                              " s, ending at " + Seconds(summary.max_gap_at));
    }
  }

  void CheckTfTree() {
    if (!any_tf_) {
      Warn("", "no tf in the bag: scans cannot be placed on the robot");
      return;
    }
    for (const auto& [child, parent] : parent_) {
      std::set<std::string> seen = {child};
      std::string frame = parent;
      while (true) {
        if (!seen.insert(frame).second) {
          Error("", "tf has a cycle through '" + child + "'");
          break;
        }
        const auto up = parent_.find(frame);
        if (up == parent_.end()) break;
        frame = up->second;
      }
    }
  }

  void CheckScanFramesReachOdometry() {
    if (!any_tf_) return;
    const std::set<std::string> targets =
        odometry_frames_.empty() ? std::set<std::string>{"odom"} : odometry_frames_;
    for (const auto& [topic, frame] : scan_frames_) {
      std::set<std::string> seen;
      std::string at = frame;
      bool reached = targets.count(at) > 0;
      while (!reached && seen.insert(at).second) {
        const auto up = parent_.find(at);
        if (up == parent_.end()) break;
        at = up->second;
        reached = targets.count(at) > 0;
      }
      if (!reached) {
        Error(topic, "scan frame '" + frame + "' has no tf path to the odometry frame '" + *targets.begin() + "'");
      }
    }
  }

  BagValidateOptions options_;
  std::map<std::string, TopicState> topics_;
  std::map<std::string, std::string> parent_;
  std::set<std::string> two_parents_;
  std::map<std::string, StampSeries> edges_;
  std::map<std::string, std::tuple<double, double, double>> last_translation_;  // edge -> stamp, x, y
  std::map<std::string, std::string> scan_frames_;
  std::set<std::string> odometry_frames_;
  std::vector<Finding> findings_;
  bool any_tf_ = false;
  std::size_t map_reported_ = 0;
};

}  // namespace

std::size_t BagReport::errors() const {
  return static_cast<std::size_t>(std::count_if(findings.begin(), findings.end(),
                                                [](const Finding& f) { return f.severity == Severity::kError; }));
}

std::size_t BagReport::warnings() const { return findings.size() - errors(); }

BagReport ValidateBag(const std::string& path, const BagValidateOptions& options) {
  Validator validator(options);
  try {
    rosbag::Bag bag(path, rosbag::bagmode::Read);
    rosbag::View view(bag);
    for (const rosbag::MessageInstance& message : view) validator.Read(message);
  } catch (const rosbag::BagException& error) {
    throw BagValidateError("cannot read bag '" + path + "': " + error.what());
  } catch (const ros::Exception& error) {
    throw BagValidateError("cannot decode a message of bag '" + path + "': " + error.what());
  }
  return validator.Finish(path);
}

std::string FormatBagReport(const BagReport& report) {
  std::ostringstream out;
  out << "bag " << report.path << "\n";
  for (const TopicSummary& topic : report.topics) {
    out << "  " << std::left << std::setw(20) << topic.topic << " " << std::setw(22) << topic.type << std::right
        << std::setw(7) << topic.messages << " msgs  " << Seconds(topic.first_stamp) << " .. "
        << Seconds(topic.last_stamp);
    if (topic.median_period > 0.0) {
      out << "  " << std::setprecision(3) << std::fixed << 1.0 / topic.median_period << " Hz (median), largest gap "
          << topic.max_gap << " s";
    }
    if (topic.beams) out << "  " << *topic.beams << " beams";
    if (!topic.frame_id.empty()) out << "  frame " << topic.frame_id;
    out << "\n";
  }
  if (!report.parent.empty()) {
    out << "  tf tree (child <- parent):";
    for (const auto& [child, parent] : report.parent) out << " " << child << " <- " << parent << ";";
    out << "\n";
  }
  for (const Finding& finding : report.findings) {
    out << (finding.severity == Severity::kError ? "  ERROR   " : "  warning ")
        << (finding.topic.empty() ? "" : finding.topic + ": ") << finding.message << "\n";
  }
  out << report.errors() << " errors, " << report.warnings() << " warnings\n";
  return out.str();
}

}  // namespace sar_slam::ros_bridge
