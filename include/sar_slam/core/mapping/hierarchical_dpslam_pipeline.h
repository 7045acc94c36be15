// The `dpslam` pipeline with `hierarchical/enabled: true`: hierarchical DP-SLAM
// (core/dpslam/hierarchical_dpslam.h) behind the common pipeline contract, cutting the best
// high-level particle's trajectory into sub-maps as the flat pipeline does (mapping/submap_stream.h).
#pragma once

#include "sar_slam/core/dpslam/hierarchical_dpslam.h"
#include "sar_slam/core/mapping/pipeline.h"
#include "sar_slam/core/mapping/submap_stream.h"

#include <vector>

namespace sar_slam::core {

class HierarchicalDpSlamPipeline final : public MappingPipeline, public SubmapSource {
 public:
  /// @throws std::invalid_argument when any of the options fail validation.
  HierarchicalDpSlamPipeline(const DpSlamOptions& low, const HierarchicalDpSlamOptions& options, std::uint64_t seed,
                             const SubmapOptions& submap = {})
      : filter_(low, options, seed), submaps_(submap) {}

  /// The name offline_mapper runs it under: the hierarchy is a parameter of `dpslam`.
  std::string name() const override { return "dpslam"; }
  bool AddScan(const ScanInput& input) override {
    filter_.AddScan(input.scan, input.odom_pose, input.laser_mount);
    trajectory_stale_ = true;
    submaps_.Push(input, filter_);
    return true;
  }
  /// The best high-level particle's trajectory, rebuilt only when asked after a new scan.
  const Trajectory2D& trajectory() const override {
    if (trajectory_stale_) {
      trajectory_ = filter_.BestTrajectory();
      trajectory_stale_ = false;
    }
    return trajectory_;
  }
  MapData Map() const override { return filter_.BestMap(); }

  const HierarchicalDpSlam& filter() const { return filter_; }

  void FinishSubmaps() override { submaps_.Finish(filter_); }
  const std::vector<Submap>& submaps() const override { return submaps_.submaps(); }

 private:
  HierarchicalDpSlam filter_;
  SubmapStream submaps_;
  mutable Trajectory2D trajectory_;
  mutable bool trajectory_stale_ = false;
};

}  // namespace sar_slam::core
