#include "sar_slam/ros/offline_mapper.h"

#include "sar_slam/core/dpslam/submap_io.h"
#include "sar_slam/core/eval/map_agreement.h"
#include "sar_slam/core/grid/map_io.h"
#include "sar_slam/core/io/tum.h"
#include "sar_slam/core/mapping/dpslam_pipeline.h"
#include "sar_slam/core/mapping/hierarchical_dpslam_pipeline.h"
#include "sar_slam/core/mapping/pipeline_factory.h"
#include "sar_slam/core/viz/map_render.h"
#include "sar_slam/ros/bag_scan_reader.h"
#include "sar_slam/ros/msg_conversion.h"
#include "sar_slam/ros/node_constants.h"

#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <optional>
#include <ostream>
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

std::string JsonString(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

// A figure the pipeline has, streamed with the stream's format, or null when it has none.
template <typename T>
struct OrNull {
  std::optional<T> value;
};
template <typename T>
std::ostream& operator<<(std::ostream& out, const OrNull<T>& o) {
  return o.value ? out << *o.value : out << "null";
}
template <typename T>
OrNull<T> JsonOrNull(const std::optional<T>& value) {
  return {value};
}

core::Status WriteStats(const std::string& path, const OfflineMapperOptions& options, const OfflineMapperReport& r) {
  std::ofstream out(path);
  if (!out) return core::Status::Error(path + ": cannot open for writing");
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
      << "  \"map_agreement_endpoints\": " << r.agreement_endpoints << ",\n"
      << "  \"submaps\": " << JsonOrNull(r.submaps) << ",\n"
      << "  \"resamplings\": " << JsonOrNull(r.resamplings) << ",\n"
      << "  \"shared_insertions\": " << JsonOrNull(r.shared_insertions) << ",\n"
      << "  \"shared_proposals\": " << JsonOrNull(r.shared_proposals) << ",\n"
      << "  \"wide_climbs\": " << JsonOrNull(r.wide_climbs) << ",\n"
      << "  \"prior_floor_linear\": "
      << JsonOrNull(r.prior_floor ? std::optional<double>(r.prior_floor->linear) : std::nullopt) << ",\n"
      << "  \"prior_floor_angular\": "
      << JsonOrNull(r.prior_floor ? std::optional<double>(r.prior_floor->angular) : std::nullopt) << ",\n"
      << "  \"odometry_scale\": " << JsonOrNull(r.odometry_scale) << ",\n"
      << "  \"ground_truth_poses\": " << r.ground_truth_poses << ",\n"
      << "  \"ground_truth_skipped\": " << r.ground_truth_skipped << "\n"
      << "}\n";
  out.close();
  if (!out) return core::Status::Error(path + ": write failed (disk full?)");
  return core::Status::Ok();
}

// The bag's ground truth (kGroundTruthOdomTopic, as make_demo_bag and carmen_to_bag write it) as a
// trajectory in stamp order; messages whose pose or stamp is not usable are counted in *skipped.
core::Trajectory2D ReadGroundTruth(const std::string& bag_path, std::size_t* skipped) {
  core::Trajectory2D out;
  rosbag::Bag bag(bag_path, rosbag::bagmode::Read);
  for (const rosbag::MessageInstance& m : rosbag::View(bag, rosbag::TopicQuery(kGroundTruthOdomTopic))) {
    const nav_msgs::Odometry::ConstPtr odom = m.instantiate<nav_msgs::Odometry>();
    const std::optional<core::Pose2D> pose = odom ? FromRosPose(odom->pose.pose) : std::nullopt;
    if (!pose || odom->header.stamp.isZero()) {
      ++*skipped;
      continue;
    }
    out.emplace_back(FromRosTime(odom->header.stamp), *pose);
  }
  std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.stamp < b.stamp; });
  return out;
}

// Removes what an earlier run left in `out_dir` that this one will not write again: its
// ground_truth.tum (when this bag has none), its sub-map grids numbered `submaps` or higher
// (submaps/NNN.pgm and .yaml; this run writes 0 .. submaps - 1 over the rest), and submaps.json
// when this pipeline has no sub-maps (`submaps` empty). Only files of those names go; anything else
// in the folder stays. Returns the names removed.
std::vector<std::string> RemoveStaleOutputs(const std::string& out_dir, bool ground_truth,
                                            std::optional<std::size_t> submaps) {
  std::vector<std::string> removed;
  const auto remove = [&removed](const fs::path& path, const std::string& name) {
    std::error_code ec;
    if (fs::is_regular_file(path, ec) && fs::remove(path, ec)) removed.push_back(name);
  };
  if (!ground_truth) remove(fs::path(out_dir) / "ground_truth.tum", "ground_truth.tum");
  if (!submaps) remove(fs::path(out_dir) / "submaps.json", "submaps.json");
  const fs::path grids = fs::path(out_dir) / "submaps";
  const std::size_t kept = submaps.value_or(0);
  std::error_code ec;
  std::size_t grid_files = 0;
  for (fs::directory_iterator it(grids, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string stem = it->path().stem().string();
    const std::string extension = it->path().extension().string();
    const bool numbered = !stem.empty() && stem.size() < 10 &&
                          std::all_of(stem.begin(), stem.end(), [](char c) { return c >= '0' && c <= '9'; });
    if (!numbered || (extension != ".pgm" && extension != ".yaml") || std::stoul(stem) < kept) continue;
    std::error_code removed_ec;
    if (it->is_regular_file(removed_ec) && fs::remove(it->path(), removed_ec)) ++grid_files;
  }
  if (grid_files > 0) removed.push_back("submaps/ (" + std::to_string(grid_files) + " grid files)");
  if (!submaps) fs::remove(grids, ec);  // only if empty: a folder with other files stays
  return removed;
}

}  // namespace

core::Result<OfflineMapperReport> RunOfflineMapper(const OfflineMapperOptions& options,
                                                   std::vector<core::MountedScan>* used_scans) {
  const auto wall_start = std::chrono::steady_clock::now();
  const double cpu_start = CpuSeconds();
  OfflineMapperReport report;

  const core::Result<core::ParamMap> params = core::LoadParamFileIfGiven(options.config);
  if (!params.ok()) return params.status();
  core::Result<std::shared_ptr<core::MappingPipeline>> created =
      core::CreatePipeline(options.pipeline, params.value(), options.seed);
  if (!created.ok()) return created.status();
  core::MappingPipeline& pipeline = *created.value();

  BagScanReader reader;
  const core::Status opened =
      reader.Open({options.bag, options.scan_topic, options.odom_frame, options.base_frame});
  if (!opened.ok()) return opened;
  std::error_code ec;
  fs::create_directories(options.out_dir, ec);
  if (ec) return core::Status::Error("cannot create the output folder '" + options.out_dir + "': " + ec.message());
  {
    // Found out now, not after the whole mapping run: can this process write there?
    const fs::path probe = fs::path(options.out_dir) / (".offline_mapper_probe_" + std::to_string(::getpid()));
    const bool writable = static_cast<bool>(std::ofstream(probe));
    fs::remove(probe, ec);
    if (!writable) {
      return core::Status::Error("cannot write in the output folder '" + options.out_dir +
                                 "' (permissions? read-only file system?)");
    }
  }

  try {
    ProgressBar progress(options.progress, reader.scan_messages());
    // The scans used, to place their endpoints again with the final trajectory.
    std::vector<core::MountedScan> used;
    const core::Status read = reader.ForEach(
        [&](core::ScanInput& input) {
          if (!pipeline.AddScan(input)) return false;
          used.push_back({std::move(input.scan), input.laser_mount});
          return true;
        },
        0, [&progress](std::size_t n) { progress.Update(n); });
    const BagScanCounts& counts = reader.counts();
    report.scans_read = counts.scans_read;
    report.dropped = counts.dropped;
    report.tf_messages = counts.tf_messages;
    report.tf_rejected = counts.tf_rejected;
    if (!read.ok()) return read;
    report.scans_used = used.size();
    if (used.empty()) {
      std::string reasons;
      for (const auto& [reason, count] : report.dropped) {
        reasons += (reasons.empty() ? "" : ", ") + std::to_string(count) + " " + reason;
      }
      return core::Status::Error("no usable scan in '" + options.bag + "' (" + std::to_string(report.scans_read) +
                                 " read, dropped: " + reasons + "); check the bag with bag_validate");
    }

    const core::Trajectory2D& trajectory = pipeline.trajectory();
    const core::MapData map = pipeline.Map();
    const std::string out = options.out_dir + "/";
    const core::Trajectory2D ground_truth = ReadGroundTruth(options.bag, &report.ground_truth_skipped);
    core::SaveMap(map, out + "map");
    core::WriteTumFile(out + "trajectory.tum", trajectory);
    if (!ground_truth.empty()) core::WriteTumFile(out + "ground_truth.tum", ground_truth);
    report.ground_truth_poses = ground_truth.size();
    core::WriteMapPng(out + "map.png", map, trajectory);
    auto* source = dynamic_cast<core::SubmapSource*>(&pipeline);
    if (source != nullptr) source->FinishSubmaps();
    report.removed_stale =
        RemoveStaleOutputs(options.out_dir, !ground_truth.empty(),
                           source != nullptr ? std::optional<std::size_t>(source->submaps().size()) : std::nullopt);
    if (source != nullptr) {
      core::WriteSubmaps(options.out_dir, source->submaps());
      report.submaps = source->submaps().size();
    }
    if (auto* hierarchical = dynamic_cast<core::HierarchicalDpSlamPipeline*>(&pipeline)) {
      report.resamplings = hierarchical->filter().resamplings();
    }
    if (auto* dpslam = dynamic_cast<core::DpSlamPipeline*>(&pipeline)) {
      report.resamplings = dpslam->filter().resamplings();
      report.shared_insertions = dpslam->filter().shared_insertions();
      report.shared_proposals = dpslam->filter().shared_proposals();
      report.wide_climbs = dpslam->filter().wide_climbs();
      report.prior_floor = dpslam->filter().prior_floor();
      report.odometry_scale = dpslam->filter().odometry_scale();
    }

    std::vector<Eigen::Vector2d> endpoints;
    for (std::size_t i = 0; i < used.size() && i < trajectory.size(); ++i) {
      const std::vector<Eigen::Vector2d> points = core::ScanToPoints(used[i].scan, trajectory[i].pose * used[i].mount);
      endpoints.insert(endpoints.end(), points.begin(), points.end());
    }
    const core::MapAgreement agreement = core::ScoreMapAgreement(map, endpoints);
    report.map_agreement = agreement.fraction();
    report.agreement_endpoints = agreement.endpoints;
    report.bag_seconds = trajectory.back().stamp - trajectory.front().stamp;
    if (used_scans != nullptr) *used_scans = std::move(used);
  } catch (const core::MapIoError& e) {
    return core::Status::Error(e.what());
  } catch (const core::SubmapIoError& e) {
    return core::Status::Error(e.what());
  } catch (const std::runtime_error& e) {
    return core::Status::Error(std::string("writing the outputs failed: ") + e.what());
  }

  report.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  report.cpu_seconds = CpuSeconds() - cpu_start;
  report.peak_memory_mb = PeakMemoryMb();
  if (core::Status written = WriteStats(options.out_dir + "/stats.json", options, report); !written.ok()) return written;
  return report;
}

}  // namespace sar_slam::ros_bridge
