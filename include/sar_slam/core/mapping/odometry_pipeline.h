// The simplest pipeline: the map built with the odometry poses as they are (no correction).
// It is the baseline every SLAM pipeline is compared against and the plumbing check of the offline
// tools: with exact poses (a corrected log) it draws the true map.
#pragma once

#include "sar_slam/core/grid/occupancy_grid.h"
#include "sar_slam/core/mapping/pipeline.h"

namespace sar_slam::core {


class OdometryPipeline final : public MappingPipeline {
 public:
  /// @throws std::invalid_argument when the grid options are invalid.
  explicit OdometryPipeline(const GridOptions& options);

  std::string name() const override { return "odometry"; }
  bool AddScan(const ScanInput& input) override;
  const Trajectory2D& trajectory() const override { return trajectory_; }
  MapData Map() const override { return grid_.ToMapData(); }

  const OccupancyGrid& grid() const { return grid_; }

 private:
  OccupancyGrid grid_;
  Trajectory2D trajectory_;
};

}  // namespace sar_slam::core
