#include "sar_slam/core/eval/map_agreement.h"

#include <cmath>

namespace sar_slam::core {

MapAgreement ScoreMapAgreement(const MapData& map, const std::vector<Eigen::Vector2d>& endpoints,
                               int occupied_value) {
  MapAgreement score;
  score.endpoints = endpoints.size();
  auto occupied = [&](int col, int row) {
    return col >= 0 && row >= 0 && col < map.width && row < map.height && map.at(col, row) >= occupied_value;
  };
  for (const Eigen::Vector2d& p : endpoints) {
    const int col = static_cast<int>(std::floor((p.x() - map.origin.x()) / map.resolution));
    const int row = static_cast<int>(std::floor((p.y() - map.origin.y()) / map.resolution));
    bool near = false;
    for (int dr = -1; dr <= 1 && !near; ++dr) {
      for (int dc = -1; dc <= 1 && !near; ++dc) near = occupied(col + dc, row + dr);
    }
    if (near) ++score.agreeing;
  }
  return score;
}

}  // namespace sar_slam::core
