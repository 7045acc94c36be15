// A log-odds occupancy grid whose bounds grow as the robot explores (or stay fixed), and the
// insertion of laser scans into it by ray casting.
#pragma once

#include "sar_slam/core/grid/grid_options.h"
#include "sar_slam/core/grid/map_data.h"
#include "sar_slam/core/sensors/laser_scan.h"

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace sar_slam::core {

/// Integer cell index: x is the column, y the row, both counted from the grid's origin cell.
using CellIndex = Eigen::Vector2i;

enum class CellState { kUnknown, kFree, kOccupied };

/// Log-odds occupancy grid (Moravec & Elfes 1985; Thrun et al., Probabilistic Robotics, ch. 9).
/// A cell that was never observed is unknown, whatever its log-odds; an observed cell is occupied when
/// its probability is above occupied_threshold, free when below free_threshold.
class OccupancyGrid {
 public:
  /// An empty grid. With options.fixed_size the bounds are [origin, origin + width_m x height_m);
  /// otherwise the grid starts empty and grows to contain every scan inserted.
  /// @throws std::invalid_argument when options.Validate() reports a problem.
  explicit OccupancyGrid(const GridOptions& options);

  const GridOptions& options() const { return options_; }
  double resolution() const { return options_.resolution; }
  /// World position of the lower-left corner of cell (0, 0).
  const Eigen::Vector2d& origin() const { return origin_; }
  int width() const { return width_; }
  int height() const { return height_; }

  /// The cell containing a world point (floor: a point on a cell border belongs to the cell above/right).
  CellIndex WorldToCell(const Eigen::Vector2d& point) const;
  /// The world position of a cell's centre.
  Eigen::Vector2d CellCenter(const CellIndex& cell) const;
  bool Contains(const CellIndex& cell) const;

  /// Log-odds of a cell; 0 for cells outside the grid or never observed.
  float LogOdds(const CellIndex& cell) const;
  bool Observed(const CellIndex& cell) const;
  /// Occupancy probability 1 - 1/(1 + exp(l)); 0.5 for unknown cells.
  double Probability(const CellIndex& cell) const;
  CellState State(const CellIndex& cell) const;

  /// Adds `delta` to a cell's log-odds, clamped to [log_odds_min, log_odds_max], and marks it
  /// observed. Cells outside a fixed grid are ignored (returns false); a growable grid grows.
  bool Update(const CellIndex& cell, float delta);

  /// Grows a growable grid so that the world box [min, max] lies inside it (plus a margin, so that
  /// growth is amortised). No effect on a fixed grid.
  void EnsureContains(const Eigen::Vector2d& min, const Eigen::Vector2d& max);

  /// Counts of what one InsertScan did.
  struct InsertStats {
    std::size_t hits = 0;            ///< beams that marked an obstacle
    std::size_t cleared_only = 0;    ///< no-return beams that cleared free space only
    std::size_t ignored = 0;         ///< too-close and invalid beams (no information)
    std::size_t outside = 0;         ///< cell updates that fell outside a fixed grid
  };

  /// Inserts one scan whose beams were resolved in the map frame (ScanToBeams with the sensor pose).
  /// Every cell a beam passes through before its end gets log_odds_miss; the end cell of a hit gets
  /// log_odds_hit. Within one scan a cell is updated once, a hit taking precedence over a miss.
  /// A no-return beam (+inf or above range_max) clears free space only up to
  /// no_return_clear_distance (0: not at all) and marks nothing; a hit beyond max_usable_range
  /// (when > 0) is treated the same way, cut at max_usable_range.
  InsertStats InsertScan(const std::vector<Beam>& beams);

  /// Exports the map with nav_msgs/OccupancyGrid cell semantics: unknown -1, free 0, occupied 100,
  /// and in between round(100 p) for observed cells whose state is neither.
  MapData ToMapData() const;

  /// Number of cells in each state.
  std::size_t CountCells(CellState state) const;

 private:
  std::size_t Index(const CellIndex& cell) const {
    return static_cast<std::size_t>(cell.y()) * width_ + cell.x();
  }
  void Resize(const CellIndex& new_min, const CellIndex& new_max_exclusive);
  // Walks the cells from `from` to `to` (Bresenham), calling visit(cell) for every cell but `to`.
  template <typename Visit>
  void Trace(const CellIndex& from, const CellIndex& to, Visit&& visit) const;

  GridOptions options_;
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();
  int width_ = 0;
  int height_ = 0;
  std::vector<float> log_odds_;
  std::vector<std::uint8_t> observed_;
  // Per-cell id of the last scan that touched it, so each scan updates a cell at most once.
  std::vector<std::uint32_t> last_scan_;
  std::uint32_t scan_counter_ = 0;
};

}  // namespace sar_slam::core
