// The `dpslam` pipeline: the DP-SLAM particle filter (core/dpslam/dpslam_filter.h) behind the
// common pipeline contract, so offline_mapper runs it like any other. It also cuts the best
// particle's trajectory into sub-maps (core/dpslam/submap.h) as the scans arrive. A sub-map's poses
// are frozen on the filter's time; its grid is built on a thread of its own meanwhile (the filter's
// serial steps leave a core idle), and submaps() waits for the grids still being built.
#pragma once

#include "sar_slam/core/dpslam/dpslam_filter.h"
#include "sar_slam/core/dpslam/submap.h"
#include "sar_slam/core/mapping/pipeline.h"

#include <deque>
#include <future>
#include <vector>

namespace sar_slam::core {

class DpSlamPipeline final : public MappingPipeline {
 public:
  /// @throws std::invalid_argument when either options fail their Validate().
  DpSlamPipeline(const DpSlamOptions& options, std::uint64_t seed, const SubmapOptions& submap = {})
      : filter_(options, seed), cutter_(submap) {}

  std::string name() const override { return "dpslam"; }
  bool AddScan(const ScanInput& input) override {
    filter_.AddScan(input.scan, input.odom_pose, input.laser_mount);
    trajectory_stale_ = true;
    if (cutter_.Push(input.scan, input.odom_pose, input.laser_mount)) Freeze();
    return true;
  }
  /// The best particle's trajectory, rebuilt from the ancestry only when asked after a new scan.
  const Trajectory2D& trajectory() const override {
    if (trajectory_stale_) {
      trajectory_ = filter_.BestTrajectory();
      trajectory_stale_ = false;
    }
    return trajectory_;
  }
  MapData Map() const override { return filter_.BestMap(); }

  const DpSlamFilter& filter() const { return filter_; }

  /// The sub-maps cut so far, in order (waits for the grids still being built).
  const std::vector<Submap>& submaps() const {
    for (; !building_.empty(); building_.pop_front()) submaps_.push_back(building_.front().get());
    return submaps_;
  }
  /// Freezes the unfinished segment as a last sub-map (end of the log), if it holds two scans.
  void FinishSubmaps() {
    if (cutter_.segment_scans() >= 2) Freeze();
  }

 private:
  // Freezes the current segment (SubmapCutter::Cut, with the grid built on another thread).
  void Freeze() {
    building_.push_back(std::async(std::launch::async, BuildSubmapGrid,
                                   cutter_.Freeze(filter_.BestTrajectory(), filter_.Particles())));
  }

  DpSlamFilter filter_;
  SubmapCutter cutter_;
  mutable std::deque<std::future<Submap>> building_;  // cut in this order, after submaps_
  mutable std::vector<Submap> submaps_;
  mutable Trajectory2D trajectory_;
  mutable bool trajectory_stale_ = false;
};

}  // namespace sar_slam::core
