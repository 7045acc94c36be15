#include "sar_slam/core/grid/grid_options.h"

#include <cmath>

namespace sar_slam::core {
namespace {

// Log-odds of a probability: the value a cell's log-odds must pass for its probability to pass p.
double Logit(double p) { return std::log(p / (1.0 - p)); }

}  // namespace

const OptionSchema<GridOptions>& GridOptions::Schema() {
  using O = GridOptions;
  static const OptionSchema<O> schema =
      OptionSchema<O>()
          .Double("resolution", &O::resolution, Range::OpenClosed(0.0, 10.0), "cell size in metres")
          .Bool("fixed_size", &O::fixed_size,
                "fix the bounds to width_m x height_m from (origin_x, origin_y); false: they grow as the robot explores")
          .Double("width_m", &O::width_m, Range::OpenClosed(0.0, 10000.0),
                  "extent along x in metres (fixed_size only)")
          .Double("height_m", &O::height_m, Range::OpenClosed(0.0, 10000.0),
                  "extent along y in metres (fixed_size only)")
          .Double("origin_x", &O::origin_x, Range::Any(),
                  "x of the lower-left corner of cell (0, 0) in metres (fixed_size only)")
          .Double("origin_y", &O::origin_y, Range::Any(),
                  "y of the lower-left corner of cell (0, 0) in metres (fixed_size only)")
          .Double("log_odds_hit", &O::log_odds_hit, Range::OpenClosed(0.0, 10.0),
                  "log-odds added to the end cell of a hit")
          .Double("log_odds_miss", &O::log_odds_miss, Range::ClosedOpen(-10.0, 0.0),
                  "log-odds added to each cell a beam passes through")
          .Double("log_odds_min", &O::log_odds_min, Range::Closed(-100.0, 100.0), "lower clamp of a cell's log-odds")
          .Double("log_odds_max", &O::log_odds_max, Range::Closed(-100.0, 100.0), "upper clamp of a cell's log-odds")
          .Double("no_return_clear_distance", &O::no_return_clear_distance, Range::Closed(0.0, 1000.0),
                  "free space along a no-return beam is cleared up to this distance in metres; 0 disables")
          .Double("max_usable_range", &O::max_usable_range, Range::Closed(0.0, 1000.0),
                  "hits farther than this (metres) are treated as no-return beams; 0 = the scan's range_max")
          .Double("occupied_threshold", &O::occupied_threshold, Range::Open(0.0, 1.0),
                  "a cell with a higher occupancy probability is occupied (map_server occupied_thresh)")
          .Double("free_threshold", &O::free_threshold, Range::Open(0.0, 1.0),
                  "a cell with a lower occupancy probability is free (map_server free_thresh)")
          // log_odds_hit > 0 > log_odds_miss is part of their ranges; the rules relate options.
          .Rule("log_odds_min < log_odds_max", {"log_odds_min", "log_odds_max"},
                [](const O& o) { return o.log_odds_min < o.log_odds_max; })
          .Rule("free_threshold < occupied_threshold", {"free_threshold", "occupied_threshold"},
                [](const O& o) { return o.free_threshold < o.occupied_threshold; })
          // Without these a cell could never reach the occupied (or free) state: the map would stay
          // silently empty (or never show free space).
          .Rule("log_odds_max > log(occupied_threshold / (1 - occupied_threshold))",
                {"log_odds_max", "occupied_threshold"},
                [](const O& o) { return o.log_odds_max > Logit(o.occupied_threshold); })
          .Rule("log_odds_min < log(free_threshold / (1 - free_threshold))", {"log_odds_min", "free_threshold"},
                [](const O& o) { return o.log_odds_min < Logit(o.free_threshold); })
          .Rule("a fixed grid is at least one cell wide and high (width_m, height_m >= resolution)",
                {"fixed_size", "width_m", "height_m", "resolution"},
                [](const O& o) { return !o.fixed_size || (o.width_m >= o.resolution && o.height_m >= o.resolution); });
  return schema;
}

}  // namespace sar_slam::core
