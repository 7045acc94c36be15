// The measurement behind bench/dpslam_scaling.sh: the DP-SLAM filter run over one recorded scan
// sequence with each map store, timing every update and sampling the store's size after it. It tests
// the claim of Eliazar & Parr (IJCAI 2003, section 3) that the shared ancestry grid makes a filter
// step cost O(P B) (P particles, B cells observed per scan) where copying a map per particle costs
// O(P M) at every resampling (M cells per map). Everything but the store is the same code
// (BasicDpSlamFilter), and with one seed both stores give the same trajectory, which each row
// carries so the caller can check it.
#pragma once

#include "sar_slam/core/dpslam/dpslam_filter.h"
#include "sar_slam/core/mapping/pipeline.h"

#include <cstdint>
#include <string>
#include <vector>

namespace sar_slam::core {

enum class MapStore { kAncestryGrid, kMapCopy };

/// "ancestry" or "map_copy".
std::string ToString(MapStore store);

/// One store and particle count over a scan sequence.
struct ScalingRun {
  MapStore store = MapStore::kAncestryGrid;
  int particles = 0;
  std::vector<double> update_ms;   ///< wall time of each AddScan, in order
  std::vector<bool> resampled;     ///< whether each AddScan resampled (the map-copy store copies then)
  std::size_t peak_bytes = 0;      ///< largest MemoryBytes() seen after an update (the map-copy
                                   ///< store is larger still inside a resampling, before Prune)
  std::size_t final_bytes = 0;     ///< MemoryBytes() after the last update
  std::size_t entries = 0;         ///< entry_count() after the last update
  std::size_t nodes = 0;           ///< node_count() after the last update
  std::size_t resamplings = 0;
  std::size_t copied_bytes = 0;    ///< map data copied by AddChild (map-copy store; 0 for the ancestry grid)
  Trajectory2D trajectory;         ///< the best particle's, after the last update
};

/// Runs a filter with `options` (its `particles` replaced by `particles`) and `seed` over `scans`.
/// @throws std::invalid_argument when the options are invalid.
ScalingRun MeasureScaling(MapStore store, int particles, const DpSlamOptions& options, std::uint64_t seed,
                          const std::vector<ScanInput>& scans);

/// The q-quantile (0 <= q <= 1) of `values` by the nearest-rank method: the smallest value with at
/// least a fraction q of the values at or below it (q = 0 gives the minimum). 0 when empty.
double NearestRankQuantile(std::vector<double> values, double q);

/// Whether two trajectories are equal pose for pose, bit for bit.
bool IdenticalTrajectories(const Trajectory2D& a, const Trajectory2D& b);

/// The median of the update times of the updates that resampled (`resampled` true) or of the others.
/// 0 when there is none.
double MedianUpdateMs(const ScalingRun& run, bool resampled);

/// The median of the update times of the first (`last` false) or the last quarter of the updates:
/// how the cost changes as the map grows. 0 when there are fewer than four updates.
double QuarterMedianMs(const ScalingRun& run, bool last);

/// The table the benchmark prints: a header line, then one line per run (store, particles, median
/// and p90 ms per update, median ms of the updates that resampled and of the others, median ms of
/// the first and of the last quarter of the updates, peak and final store MiB, grid entries, tree
/// nodes, resamplings, MiB copied by AddChild).
std::string ScalingTableHeader();
std::string FormatScalingRow(const ScalingRun& run);

}  // namespace sar_slam::core
