#include "sar_slam/ros/offline_mapper.h"

#include "sar_slam/core/eval/map_agreement.h"
#include "sar_slam/core/grid/map_io.h"
#include "sar_slam/core/io/tum.h"
#include "sar_slam/core/mapping/pipeline_factory.h"
#include "sar_slam/core/viz/map_render.h"
#include "sar_slam/ros/msg_conversion.h"
#include "sar_slam/ros/node_constants.h"
#include "sar_slam/ros/tf_bridge.h"

#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2/buffer_core.h>
#include <tf2_msgs/TFMessage.h>

#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace sar_slam::ros_bridge {

namespace {

namespace fs = std::filesystem;

double CpuSeconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_utime.tv_sec + usage.ru_stime.tv_sec + 1e-6 * (usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

double PeakMemoryMb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024.0;  // ru_maxrss is in KiB on Linux
}

class ProgressBar {
 public:
  ProgressBar(bool enabled, std::size_t total) : enabled_(enabled && isatty(STDERR_FILENO)), total_(total) {}
  void Update(std::size_t done) {
    if (!enabled_ || total_ == 0) return;
    const int percent = static_cast<int>(100 * done / total_);
    if (percent == last_percent_) return;
    last_percent_ = percent;
    const int width = 40, filled = width * percent / 100;
    std::fprintf(stderr, "\r[%s%s] %3d%% %zu/%zu scans", std::string(filled, '#').c_str(),
                 std::string(width - filled, ' ').c_str(), percent, done, total_);
    if (done == total_) std::fprintf(stderr, "\n");
  }

 private:
  bool enabled_;
  std::size_t total_;
  int last_percent_ = -1;
};

// A stored scan, to place its endpoints again with the final trajectory.
struct UsedScan {
  core::LaserScan scan;
  core::Pose2D mount;
};

std::string JsonString(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

void WriteStats(const std::string& path, const OfflineMapperOptions& options, const OfflineMapperReport& r) {
  std::ofstream out(path);
  out << std::setprecision(6) << std::fixed;
  out << "{\n"
      << "  \"pipeline\": " << JsonString(options.pipeline) << ",\n"
      << "  \"bag\": " << JsonString(options.bag) << ",\n"
      << "  \"seed\": " << options.seed << ",\n"
      << "  \"wall_seconds\": " << r.wall_seconds << ",\n"
      << "  \"cpu_seconds\": " << r.cpu_seconds << ",\n"
      << "  \"peak_memory_mb\": " << r.peak_memory_mb << ",\n"
      << "  \"bag_seconds\": " << r.bag_seconds << ",\n"
      << "  \"scans_read\": " << r.scans_read << ",\n"
      << "  \"scans_used\": " << r.scans_used << ",\n"
      << "  \"scans_dropped\": {";
  bool first = true;
  for (const auto& [reason, count] : r.dropped) {
    out << (first ? "" : ",") << "\n    " << JsonString(reason) << ": " << count;
    first = false;
  }
  out << (first ? "" : "\n  ") << "},\n"
      << "  \"tf_messages\": " << r.tf_messages << ",\n"
      << "  \"tf_rejected\": " << r.tf_rejected << ",\n"
      << "  \"map_agreement\": " << r.map_agreement << ",\n"
      << "  \"map_agreement_endpoints\": " << r.agreement_endpoints << "\n"
      << "}\n";
}

}  // namespace

core::Result<OfflineMapperReport> RunOfflineMapper(const OfflineMapperOptions& options) {
  const auto wall_start = std::chrono::steady_clock::now();
  const double cpu_start = CpuSeconds();
  OfflineMapperReport report;
  const std::string scan_topic = options.scan_topic.empty() ? kScanTopic : options.scan_topic;
  const std::string odom_frame = options.odom_frame.empty() ? kOdomFrame : options.odom_frame;
  const std::string base_frame = options.base_frame.empty() ? kBaseFrame : options.base_frame;

  core::ParamMap params;
  if (!options.config.empty()) {
    core::Result<core::ParamMap> loaded = core::LoadParamFile(options.config);
    if (!loaded.ok()) return loaded.status();
    params = loaded.value();
  }
  core::Result<std::shared_ptr<core::MappingPipeline>> created =
      core::CreatePipeline(options.pipeline, params, options.seed);
  if (!created.ok()) return created.status();
  core::MappingPipeline& pipeline = *created.value();

  rosbag::Bag bag;
  try {
    bag.open(options.bag, rosbag::bagmode::Read);
  } catch (const rosbag::BagException& e) {
    return core::Status::Error("cannot read bag '" + options.bag + "': " + e.what() +
                               " (a recording that was cut off can be repaired with 'rosbag reindex')");
  }
  std::error_code ec;
  fs::create_directories(options.out_dir, ec);
  if (ec) return core::Status::Error("cannot create the output folder '" + options.out_dir + "': " + ec.message());


  try {
    // Pass 1: every transform of the bag, so that the odometry at a scan's stamp can be interpolated
    // between the transforms before and after it.
    rosbag::View tf_view(bag, rosbag::TopicQuery(std::vector<std::string>{kTfTopic, kTfStaticTopic}));
    const ros::Duration span = tf_view.size() > 0 ? tf_view.getEndTime() - tf_view.getBeginTime() : ros::Duration(0);
    tf2::BufferCore buffer(span + ros::Duration(10.0));
    const TfBridge tf(buffer);
    for (const rosbag::MessageInstance& m : tf_view) {
      const tf2_msgs::TFMessage::ConstPtr tf = m.instantiate<tf2_msgs::TFMessage>();
      if (!tf) continue;
      const bool is_static = m.getTopic() == kTfStaticTopic;
      for (const geometry_msgs::TransformStamped& t : tf->transforms) {
        ++report.tf_messages;
        if (!buffer.setTransform(t, "bag", is_static)) ++report.tf_rejected;
      }
    }

    // Pass 2: the scans, in bag order.
    rosbag::View scan_view(bag, rosbag::TopicQuery(scan_topic));
    if (scan_view.size() == 0) {
      return core::Status::Error("bag '" + options.bag + "' has no messages on " + scan_topic +
                                 " (is the scan topic right? pass --scan-topic)");
    }
    ProgressBar progress(options.progress, scan_view.size());
    std::vector<UsedScan> used;
    std::size_t beam_count = 0;
    double last_stamp = -1.0;
    auto drop = [&report](const std::string& reason) { ++report.dropped[reason]; };
    for (const rosbag::MessageInstance& m : scan_view) {
      progress.Update(++report.scans_read);
      const sensor_msgs::LaserScan::ConstPtr msg = m.instantiate<sensor_msgs::LaserScan>();
      if (!msg) {
        drop("not_a_laser_scan");
        continue;
      }
      core::ScanInput input;
      input.scan = FromRosScan(*msg);
      if (!core::ValidateScan(input.scan).empty()) {
        drop("invalid_scan_header");
        continue;
      }
      if (beam_count == 0) beam_count = input.scan.ranges.size();
      if (input.scan.ranges.size() != beam_count) {
        drop("beam_count_changed");
        continue;
      }
      if (input.scan.stamp <= last_stamp) {
        drop("stamp_not_increasing");
        continue;
      }
      // Offline, the whole odometry is in the buffer: interpolate or refuse, never hold or extrapolate.
      const Pose2DLookup odom = tf.LookupPose2D(odom_frame, base_frame, msg->header.stamp);
      if (!odom.ok()) {
        drop(std::string("no_odometry_at_stamp: ") + ToString(odom.failure));
        continue;
      }
      const Pose2DLookup mount = tf.LookupPose2D(base_frame, msg->header.frame_id, ros::Time(0));
      if (!mount.ok()) {
        drop(std::string("no_laser_mount_transform: ") + ToString(mount.failure));
        continue;
      }
      input.odom_pose = *odom.pose;
      input.laser_mount = *mount.pose;
      if (!pipeline.AddScan(input)) {
        drop("rejected_by_pipeline");
        continue;
      }
      last_stamp = input.scan.stamp;
      used.push_back({std::move(input.scan), input.laser_mount});
    }
    bag.close();
    report.scans_used = used.size();
    if (used.empty()) {
      return core::Status::Error("no usable scan in '" + options.bag + "' (dropped: " +
                                 std::to_string(report.scans_read) + "); check the tf tree with bag_validate");
    }

    const core::Trajectory2D& trajectory = pipeline.trajectory();
    const core::MapData map = pipeline.Map();
    const std::string out = options.out_dir + "/";
    core::SaveMap(map, out + "map");
    core::WriteTumFile(out + "trajectory.tum", trajectory);
    core::WriteMapPng(out + "map.png", map, trajectory);

    std::vector<Eigen::Vector2d> endpoints;
    for (std::size_t i = 0; i < used.size() && i < trajectory.size(); ++i) {
      const std::vector<Eigen::Vector2d> points = core::ScanToPoints(used[i].scan, trajectory[i].pose * used[i].mount);
      endpoints.insert(endpoints.end(), points.begin(), points.end());
    }
    const core::MapAgreement agreement = core::ScoreMapAgreement(map, endpoints);
    report.map_agreement = agreement.fraction();
    report.agreement_endpoints = agreement.endpoints;
    report.bag_seconds = trajectory.back().stamp - trajectory.front().stamp;
  } catch (const rosbag::BagException& e) {
    return core::Status::Error("bag '" + options.bag + "' is damaged: " + e.what());
  } catch (const core::MapIoError& e) {
    return core::Status::Error(e.what());
  } catch (const std::runtime_error& e) {
    return core::Status::Error(std::string("writing the outputs failed: ") + e.what());
  }

  report.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  report.cpu_seconds = CpuSeconds() - cpu_start;
  report.peak_memory_mb = PeakMemoryMb();
  WriteStats(options.out_dir + "/stats.json", options, report);
  return report;
}

}  // namespace sar_slam::ros_bridge
