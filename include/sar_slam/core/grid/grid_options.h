// Options of the log-odds occupancy grid (core/grid/occupancy_grid.h), declared once: the member
// initializers below are the defaults, Schema() gives each option's range and documentation, and
// config/offline_mapper.yaml's `grid:` section holds the same values.
#pragma once

#include "sar_slam/core/common/params.h"
#include "sar_slam/core/common/status.h"

namespace sar_slam::core {

struct GridOptions {
  double resolution = 0.05;  ///< cell size, metres
  /// false: the bounds grow as the robot explores; true: the grid covers width_m x height_m from
  /// (origin_x, origin_y) and updates outside it are dropped.
  bool fixed_size = false;
  double width_m = 100.0;    ///< fixed_size only: extent along x, metres
  double height_m = 100.0;   ///< fixed_size only: extent along y, metres
  double origin_x = -50.0;   ///< fixed_size only: x of the lower-left corner of cell (0, 0), metres
  double origin_y = -50.0;   ///< fixed_size only: y of the lower-left corner of cell (0, 0), metres
  /// Log-odds added to the end cell of a hit: log(p / (1 - p)) with p = 0.7 gives 0.85.
  double log_odds_hit = 0.85;
  /// Log-odds added to each cell a beam passes through: p = 0.4 gives -0.4.
  double log_odds_miss = -0.4;
  /// Clamps of a cell's log-odds (p = 0.0067 and 0.9933), so that a cell seen many times can still
  /// change when the world does.
  double log_odds_min = -5.0;
  double log_odds_max = 5.0;
  /// Free space along a no-return beam (+inf or above range_max, REP-117) is cleared only up to this
  /// distance, metres; 0 = a no-return beam clears nothing. A no-return reading says only that
  /// nothing was within the sensor's range, so clearing its whole length would wipe out walls the
  /// beam merely failed to see (glass, black surfaces, grazing angles).
  double no_return_clear_distance = 4.0;
  /// Hits farther than this are treated as no-return beams, cut at this distance, metres; 0 = use
  /// each scan's range_max (gmapping's maxUrange).
  double max_usable_range = 0.0;
  /// map_server thresholds on a cell's occupancy probability: above occupied_threshold it is
  /// occupied, below free_threshold free, unknown in between.
  double occupied_threshold = 0.65;
  double free_threshold = 0.196;

  /// Names, ranges, docs and cross-field rules of the options above.
  static const OptionSchema<GridOptions>& Schema();
  /// Ranges and cross-field rules; ok when the options can build a grid.
  Status Validate() const { return Schema().Validate(*this); }
};

}  // namespace sar_slam::core
