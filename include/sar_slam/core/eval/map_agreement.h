// How well a map explains the scans it was built from: the fraction of beam endpoints, placed with
// the poses under test, that fall on or next to (within one cell of) an occupied cell. With correct
// poses the walls are thin and every endpoint lies on one; with drifting poses the walls smear and
// endpoints from later passes land in free or unknown space.
#pragma once

#include "sar_slam/core/grid/map_data.h"

#include <Eigen/Core>

#include <vector>

namespace sar_slam::core {

struct MapAgreement {
  std::size_t endpoints = 0;  ///< endpoints scored (hits of every scan)
  std::size_t agreeing = 0;   ///< of which within one cell (8-neighbourhood) of an occupied cell
  double fraction() const { return endpoints == 0 ? 0.0 : static_cast<double>(agreeing) / endpoints; }
};

/// Scores endpoints in the map frame. A cell is occupied when its value is >= occupied_value
/// (nav_msgs/OccupancyGrid values; 65 matches map_saver). Endpoints outside the map never agree.
/// The map's origin yaw must be 0 (as every map this project writes).
MapAgreement ScoreMapAgreement(const MapData& map, const std::vector<Eigen::Vector2d>& endpoints,
                               int occupied_value = 65);

}  // namespace sar_slam::core
