// The sub-map output of both DP-SLAM pipelines (flat and hierarchical): the filter's best trajectory
// cut into sub-maps (core/dpslam/submap.h) as the scans arrive. A sub-map's poses are frozen on the
// filter's time; its grid is built on a thread of its own meanwhile (the filter's serial steps leave
// a core idle), and submaps() waits for the grids still being built.
#pragma once

#include "sar_slam/core/dpslam/submap.h"
#include "sar_slam/core/mapping/pipeline.h"

#include <deque>
#include <future>
#include <vector>

namespace sar_slam::core {

/// What offline_mapper asks of a pipeline that cuts sub-maps.
class SubmapSource {
 public:
  virtual ~SubmapSource() = default;
  /// Freezes the unfinished segment as a last sub-map (end of the log), if it holds two scans.
  virtual void FinishSubmaps() = 0;
  /// The sub-maps cut so far, in order (waits for the grids still being built).
  virtual const std::vector<Submap>& submaps() const = 0;
};

/// `Filter` provides BestTrajectory() (one pose per scan processed) and Particles().
class SubmapStream {
 public:
  /// @throws std::invalid_argument when options.Validate() fails.
  explicit SubmapStream(const SubmapOptions& options) : cutter_(options) {}

  /// Call right after `filter` processed `input`'s scan.
  template <typename Filter>
  void Push(const ScanInput& input, const Filter& filter) {
    if (cutter_.Push(input.scan, input.odom_pose, input.laser_mount)) Freeze(filter);
  }
  /// SubmapSource::FinishSubmaps.
  template <typename Filter>
  void Finish(const Filter& filter) {
    if (cutter_.segment_scans() >= 2) Freeze(filter);
  }
  /// SubmapSource::submaps.
  const std::vector<Submap>& submaps() const {
    for (; !building_.empty(); building_.pop_front()) submaps_.push_back(building_.front().get());
    return submaps_;
  }

 private:
  template <typename Filter>
  void Freeze(const Filter& filter) {
    building_.push_back(
        std::async(std::launch::async, BuildSubmapGrid, cutter_.Freeze(filter.BestTrajectory(), filter.Particles())));
  }

  SubmapCutter cutter_;
  mutable std::deque<std::future<Submap>> building_;  // cut in this order, after submaps_
  mutable std::vector<Submap> submaps_;
};

}  // namespace sar_slam::core
