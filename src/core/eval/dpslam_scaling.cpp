#include "sar_slam/core/eval/dpslam_scaling.h"

#include "sar_slam/core/dpslam/map_copy_grid.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <type_traits>

namespace sar_slam::core {

namespace {

template <typename Filter>
ScalingRun Run(MapStore store, const DpSlamOptions& options, std::uint64_t seed, const std::vector<ScanInput>& scans) {
  ScalingRun run;
  run.store = store;
  run.particles = options.particles;
  Filter filter(options, seed);
  run.update_ms.reserve(scans.size());
  for (const ScanInput& input : scans) {
    const std::size_t resamplings = filter.resamplings();
    const auto start = std::chrono::steady_clock::now();
    filter.AddScan(input.scan, input.odom_pose, input.laser_mount);
    run.update_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
    run.resampled.push_back(filter.resamplings() != resamplings);
    run.peak_bytes = std::max(run.peak_bytes, filter.grid().MemoryBytes());
  }
  run.final_bytes = filter.grid().MemoryBytes();
  run.entries = filter.grid().entry_count();
  run.nodes = filter.grid().node_count();
  run.resamplings = filter.resamplings();
  if constexpr (std::is_same_v<Filter, MapCopyDpSlamFilter>) {
    run.copied_bytes = filter.grid().copied_cells() * MapCopyGrid::kCellBytes;
  }
  run.trajectory = filter.BestTrajectory();
  return run;
}

}  // namespace

std::string ToString(MapStore store) { return store == MapStore::kAncestryGrid ? "ancestry" : "map_copy"; }

ScalingRun MeasureScaling(MapStore store, int particles, const DpSlamOptions& options, std::uint64_t seed,
                          const std::vector<ScanInput>& scans) {
  DpSlamOptions o = options;
  o.particles = particles;
  return store == MapStore::kAncestryGrid ? Run<DpSlamFilter>(store, o, seed, scans)
                                          : Run<MapCopyDpSlamFilter>(store, o, seed, scans);
}

double NearestRankQuantile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double rank = std::ceil(std::clamp(q, 0.0, 1.0) * static_cast<double>(values.size()));
  const std::size_t index = rank < 1.0 ? 0 : static_cast<std::size_t>(rank) - 1;
  return values[std::min(index, values.size() - 1)];
}

double MedianUpdateMs(const ScalingRun& run, bool resampled) {
  std::vector<double> selected;
  for (std::size_t i = 0; i < run.update_ms.size() && i < run.resampled.size(); ++i) {
    if (run.resampled[i] == resampled) selected.push_back(run.update_ms[i]);
  }
  return NearestRankQuantile(std::move(selected), 0.5);
}

double QuarterMedianMs(const ScalingRun& run, bool last) {
  const std::size_t quarter = run.update_ms.size() / 4;
  if (quarter == 0) return 0.0;
  const auto begin = last ? run.update_ms.end() - static_cast<std::ptrdiff_t>(quarter) : run.update_ms.begin();
  return NearestRankQuantile(std::vector<double>(begin, begin + static_cast<std::ptrdiff_t>(quarter)), 0.5);
}

bool IdenticalTrajectories(const Trajectory2D& a, const Trajectory2D& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].stamp != b[i].stamp || a[i].pose.x != b[i].pose.x || a[i].pose.y != b[i].pose.y ||
        a[i].pose.theta != b[i].pose.theta) {
      return false;
    }
  }
  return true;
}

std::string ScalingTableHeader() {
  char line[240];
  std::snprintf(line, sizeof line, "%-9s %9s %10s %10s %12s %12s %10s %10s %10s %10s %10s %7s %11s %11s", "store",
                "particles", "median_ms", "p90_ms", "resample_ms", "other_ms", "first_q_ms", "last_q_ms", "peak_MiB",
                "final_MiB", "entries", "nodes", "resamplings", "copied_MiB");
  return line;
}

std::string FormatScalingRow(const ScalingRun& run) {
  constexpr double kMiB = 1024.0 * 1024.0;
  char line[240];
  std::snprintf(line, sizeof line,
                "%-9s %9d %10.2f %10.2f %12.2f %12.2f %10.2f %10.2f %10.1f %10.1f %10zu %7zu %11zu %11.1f",
                ToString(run.store).c_str(), run.particles, NearestRankQuantile(run.update_ms, 0.5),
                NearestRankQuantile(run.update_ms, 0.9), MedianUpdateMs(run, true), MedianUpdateMs(run, false),
                QuarterMedianMs(run, false), QuarterMedianMs(run, true), run.peak_bytes / kMiB, run.final_bytes / kMiB, run.entries, run.nodes, run.resamplings,
                run.copied_bytes / kMiB);
  return line;
}

}  // namespace sar_slam::core
