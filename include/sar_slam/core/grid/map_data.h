// A finished map in the form the outside world exchanges it: nav_msgs/OccupancyGrid semantics
// without ROS. This is what map_io reads and writes and what the ROS layer converts to a message.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace sar_slam::core {

/// Cell values as in nav_msgs/OccupancyGrid.
constexpr std::int8_t kMapUnknown = -1;
constexpr std::int8_t kMapFree = 0;
constexpr std::int8_t kMapOccupied = 100;

struct MapData {
  double resolution = 0.05;  ///< metres per cell
  /// Pose of the lower-left corner of cell (0, 0) in the map frame: x, y (m) and yaw (rad).
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  int width = 0;   ///< cells along x
  int height = 0;  ///< cells along y
  /// Row-major from the origin: cell (col, row) is cells[row * width + col]; -1 unknown, 0..100.
  std::vector<std::int8_t> cells;

  std::int8_t at(int col, int row) const { return cells[static_cast<std::size_t>(row) * width + col]; }
  std::int8_t& at(int col, int row) { return cells[static_cast<std::size_t>(row) * width + col]; }
};

}  // namespace sar_slam::core
