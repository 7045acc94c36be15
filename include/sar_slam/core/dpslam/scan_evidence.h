// One laser scan against a DP-SLAM evidence map (penetration_model.h), through any cell lookup:
// the scan's penetration log-likelihood, its insertion, and the export of evidence as a MapData.
// The flat filter (dpslam_filter.h) and the hierarchical one (hierarchical_dpslam.h) weight their
// particles, fill their maps and export them with these, so both read evidence by the same rules.
//
// `lookup(cell)` returns a `const CellEvidence*` (nullptr: never observed), `write(cell, evidence)`
// stores a cell's new evidence: an AncestryGrid view and node, or a temporary overlay over one.
#pragma once

#include "sar_slam/core/dpslam/penetration_model.h"
#include "sar_slam/core/geometry/pose2d.h"
#include "sar_slam/core/grid/map_data.h"
#include "sar_slam/core/sensors/laser_scan.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace sar_slam::core {

/// The ranges a scan is used to: hits beyond `max_usable_range` only clear free space up to it;
/// no-return beams clear up to `no_return_clear_distance` (both m; max_usable_range 0 = range_max).
struct ScanUse {
  double max_usable_range = 15.0;
  double no_return_clear_distance = 4.0;

  double Usable(const LaserScan& scan) const { return max_usable_range > 0.0 ? max_usable_range : scan.range_max; }
};

/// Σ log p(z_i | map) of every `beam_stride`-th usable hit of `scan` taken from base pose `base`
/// with the laser at `mount` (DP-SLAM 2.0's penetration likelihood, PenetrationModel).
template <typename Lookup>
double ScanLogLikelihood(const PenetrationModel& model, const Lookup& lookup, const Pose2D& base,
                         const LaserScan& scan, const Pose2D& mount, const ScanUse& use, int beam_stride,
                         double resolution) {
  const Pose2D sensor = base * mount;
  const double usable = use.Usable(scan);
  double log_likelihood = 0.0;
  for (std::size_t i = 0; i < scan.ranges.size(); i += static_cast<std::size_t>(beam_stride)) {
    const float r = scan.ranges[i];
    if (ClassifyRange(r, scan.range_min, scan.range_max) != BeamKind::kHit || r > usable) continue;
    const double angle = sensor.theta + scan.BeamAngle(i);
    log_likelihood += model.BeamLogLikelihood(lookup, sensor.translation(),
                                              Eigen::Vector2d(std::cos(angle), std::sin(angle)), r, usable, resolution);
  }
  return log_likelihood;
}

/// Calls `visit(origin, end, stops)` for every beam of `scan` that adds evidence, in beam order:
/// usable hits end at the reading with their stop (stops true); longer hits and no-return beams end
/// where they stop clearing free space (see ScanUse), without one.
template <typename Visit>
void ForEachEvidenceBeam(const Pose2D& base, const LaserScan& scan, const Pose2D& mount, const ScanUse& use,
                         const Visit& visit) {
  const Pose2D sensor = base * mount;
  const double usable = use.Usable(scan);
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const float r = scan.ranges[i];
    const BeamKind kind = ClassifyRange(r, scan.range_min, scan.range_max);
    const double angle = sensor.theta + scan.BeamAngle(i);
    const Eigen::Vector2d dir(std::cos(angle), std::sin(angle));
    if (kind == BeamKind::kHit && r <= usable) {
      visit(sensor.translation(), Eigen::Vector2d(sensor.translation() + r * dir), true);
    } else if (kind == BeamKind::kHit || kind == BeamKind::kNoReturn) {
      const double clear = std::min(kind == BeamKind::kHit ? usable : use.no_return_clear_distance, usable);
      if (clear > 0.0) visit(sensor.translation(), Eigen::Vector2d(sensor.translation() + clear * dir), false);
    }
  }
}

/// Adds every beam of `scan` to the evidence through `add(cell, delta)` (PenetrationModel::InsertHit):
/// usable hits with their stop, longer hits and no-return beams as distance only (see ScanUse).
template <typename Add>
void InsertScanEvidence(const PenetrationModel& model, const Add& add, const Pose2D& base, const LaserScan& scan,
                        const Pose2D& mount, const ScanUse& use, double resolution) {
  ForEachEvidenceBeam(base, scan, mount, use, [&](const Eigen::Vector2d& from, const Eigen::Vector2d& to, bool stops) {
    if (stops) {
      model.InsertHit(add, from, to, resolution);
    } else {
      model.InsertPass(add, from, to, resolution);
    }
  });
}

/// An `add` for InsertScanEvidence that reads a cell through `lookup(cell)` (const CellEvidence*,
/// nullptr: nothing yet) and stores the sum with `write(cell, evidence)`.
template <typename Lookup, typename Write>
auto AddThrough(Lookup lookup, Write write) {
  return [lookup, write](const LatticeCell& cell, const CellEvidence& delta) {
    write(cell, AddedEvidence(lookup(cell), delta));
  };
}

/// A cell whose beams stop in it at least this often (stops per crossing) is an obstacle, for the
/// matchers' endpoint scores and the exported maps; at most kFreeRatio, after two cells' worth of
/// distance, it is free.
constexpr double kObstacleRatio = 0.25;
constexpr double kFreeRatio = 0.05;

/// Stops per crossing of a cell (crossings = distance / resolution + stops), or -1 for a cell no
/// beam has touched (nullptr or no evidence).
inline double StopRatio(const CellEvidence* e, double resolution) {
  if (e == nullptr) return -1.0;
  const double crossings = e->distance / resolution + e->stops;
  return crossings > 0.0 ? e->stops / crossings : -1.0;
}

/// The evidence in the lattice box [lo, lo + size) as a map: occupied at a stop ratio of at least
/// 0.25, free at most 0.05 (after 2 cells of distance), else the ratio scaled into 20..65;
/// unknown where no beam went.
template <typename Lookup>
MapData EvidenceToMap(const Lookup& lookup, const LatticeCell& lo, const LatticeCell& size, double resolution) {
  MapData map;
  map.resolution = resolution;
  map.origin = Eigen::Vector3d(lo.x() * resolution, lo.y() * resolution, 0.0);
  map.width = size.x();
  map.height = size.y();
  map.cells.assign(static_cast<std::size_t>(map.width) * map.height, kMapUnknown);
  for (int row = 0; row < map.height; ++row) {
    for (int col = 0; col < map.width; ++col) {
      const CellEvidence* e = lookup(LatticeCell(lo.x() + col, lo.y() + row));
      const double ratio = StopRatio(e, resolution);
      if (ratio < 0.0) continue;
      if (ratio >= kObstacleRatio) {
        map.at(col, row) = kMapOccupied;
      } else if (ratio <= kFreeRatio && e->distance >= 2.0 * resolution) {
        map.at(col, row) = kMapFree;
      } else {
        map.at(col, row) = static_cast<std::int8_t>(std::lround(20.0 + 180.0 * ratio));
      }
    }
  }
  return map;
}

}  // namespace sar_slam::core
