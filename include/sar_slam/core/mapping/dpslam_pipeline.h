// The `dpslam` pipeline: the DP-SLAM particle filter (core/dpslam/dpslam_filter.h) behind the
// common pipeline contract, so offline_mapper runs it like any other. It also cuts the best
// particle's trajectory into sub-maps as the scans arrive (mapping/submap_stream.h).
#pragma once

#include "sar_slam/core/dpslam/dpslam_filter.h"
#include "sar_slam/core/mapping/pipeline.h"
#include "sar_slam/core/mapping/submap_stream.h"

#include <vector>

namespace sar_slam::core {

class DpSlamPipeline final : public MappingPipeline, public SubmapSource {
 public:
  /// @throws std::invalid_argument when either options fail their Validate().
  DpSlamPipeline(const DpSlamOptions& options, std::uint64_t seed, const SubmapOptions& submap = {})
      : filter_(options, seed), submaps_(submap) {}

  std::string name() const override { return "dpslam"; }
  bool AddScan(const ScanInput& input) override {
    filter_.AddScan(input.scan, input.odom_pose, input.laser_mount);
    trajectory_stale_ = true;
    submaps_.Push(input, filter_);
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

  void FinishSubmaps() override { submaps_.Finish(filter_); }
  const std::vector<Submap>& submaps() const override { return submaps_.submaps(); }

 private:
  DpSlamFilter filter_;
  SubmapStream submaps_;
  mutable Trajectory2D trajectory_;
  mutable bool trajectory_stale_ = false;
};

}  // namespace sar_slam::core
