// DP-SLAM 2.0's laser penetration model (Eliazar & Parr, "DP-SLAM 2.0", ICRA 2004, section 3).
// A cell is not simply free or occupied: it has an opacity, the mean distance a beam travels inside
// it before being stopped, estimated as (distance travelled through it) / (beams stopped in it).
// A beam crossing length x of a cell with mean free path ρ stops there with probability
// 1 - exp(-x / ρ). This handles partly occupied cells (a chair's legs, rubble, a cell a wall only
// clips) that a binary grid gets wrong, and it is what the particles' maps store (ancestry_grid.h).
#pragma once

#include "sar_slam/core/common/params.h"
#include "sar_slam/core/dpslam/ancestry_grid.h"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace sar_slam::core {

/// One cell a ray passes, with the length of the ray inside it and the distance from the ray's
/// origin to where the ray leaves it.
struct RayCell {
  LatticeCell cell;
  double length = 0.0;
  double exit_distance = 0.0;
};

/// Calls `visit(const RayCell&)` for each cell of the global lattice (cell size `resolution`) that the
/// segment from `from` to `to` crosses, in order, with exact crossing lengths (Amanatides & Woo, "A
/// Fast Voxel Traversal Algorithm", Eurographics 1987); `visit` returns false to stop early. The
/// lengths sum to |to - from|. Cells the segment only touches at a corner are not visited.
template <typename Visit>
void ForEachRayCell(const Eigen::Vector2d& from, const Eigen::Vector2d& to, double resolution, const Visit& visit);

/// The cells ForEachRayCell visits, as a list.
std::vector<RayCell> TraverseRay(const Eigen::Vector2d& from, const Eigen::Vector2d& to, double resolution);

struct PenetrationModelOptions {
  /// Standard deviation of a range reading, metres (URG-04LX: about 1 % of the range; 0.03 at 3 m).
  double range_sigma = 0.05;
  /// The prior of a cell never observed, as pseudo-observations added to every cell: mean free path
  /// prior_distance / prior_stops (default 1 m: an unknown cell stops a beam crossing 5 cm of it with
  /// probability 0.05) with the weight of prior_stops beams.
  double prior_distance = 0.5;
  double prior_stops = 0.5;
  /// Share of readings no map explains (people walking by, dust, reflections): a uniform density over
  /// [0, range_max] mixed into each beam's likelihood, so one bad beam cannot veto a particle.
  double unexplained_fraction = 0.05;
  /// Only cells within this many range_sigma of the reading are summed for the stop density; nearer
  /// cells enter only through their survival.
  double window_sigmas = 3.0;

  static const OptionSchema<PenetrationModelOptions>& Schema();
  Status Validate() const { return Schema().Validate(*this); }
};

class PenetrationModel {
 public:
  /// @throws std::invalid_argument when options.Validate() fails.
  explicit PenetrationModel(const PenetrationModelOptions& options);

  const PenetrationModelOptions& options() const { return options_; }

  /// Mean free path (m) of a cell with `evidence` (nullptr: never observed), prior included.
  double MeanFreePath(const CellEvidence* evidence) const;

  /// Probability that a beam crossing `length` metres of the cell stops inside it.
  double StopProbability(const CellEvidence* evidence, double length) const {
    return 1.0 - std::exp(-length / MeanFreePath(evidence));
  }

  /// log p(z | map) of one beam from `origin` in unit direction `direction` that read `range`
  /// (metres, a hit: range_min <= range <= range_max), with `lookup(cell)` giving a particle's view of
  /// a cell (const CellEvidence* or nullptr). p(z) = Σ_j P(stop in j) N(z; r_j, σ²) over the cells
  /// near the reading, where P(stop in j) = (1 - e^{-x_j/ρ_j}) Π_{i<j} e^{-x_i/ρ_i}, mixed with the
  /// unexplained share. `range_max` sets the uniform density.
  template <typename Lookup>
  double BeamLogLikelihood(const Lookup& lookup, const Eigen::Vector2d& origin, const Eigen::Vector2d& direction,
                           double range, double range_max, double resolution) const;

  /// What a hit beam adds to the cells it crosses, by `add(cell, delta)` (const LatticeCell&, const
  /// CellEvidence&), once per cell in order: delta.distance is the crossing length (the last cell: up
  /// to the reading), delta.stops is 1 in the cell of the reading and 0 elsewhere.
  template <typename Add>
  void InsertHit(const Add& add, const Eigen::Vector2d& origin, const Eigen::Vector2d& end, double resolution) const;

  /// The same for a beam that returned nothing within `clear_distance`: distance only, no stop.
  template <typename Add>
  void InsertPass(const Add& add, const Eigen::Vector2d& origin, const Eigen::Vector2d& end, double resolution) const;

 private:
  PenetrationModelOptions options_;
};

// ---- templates --------------------------------------------------------------------------------

namespace ray_detail {

// One axis of the traversal: the step direction, the distance along the ray to the next cell
// border, and the distance between borders.
struct Axis {
  int step;
  double next;
  double spacing;
};

inline Axis StartAxis(int cell, double from, double dir, double resolution) {
  if (dir > 0.0) return {1, ((cell + 1) * resolution - from) / dir, resolution / dir};
  if (dir < 0.0) return {-1, (cell * resolution - from) / dir, -resolution / dir};
  return {0, std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
}

}  // namespace ray_detail

template <typename Visit>
void ForEachRayCell(const Eigen::Vector2d& from, const Eigen::Vector2d& to, double resolution, const Visit& visit) {
  const Eigen::Vector2d delta = to - from;
  const double length = delta.norm();
  if (length == 0.0) return;
  const Eigen::Vector2d dir = delta / length;
  // The cell and the axes are plain scalars, each axis stepped by a select: an array indexed by the
  // axis of the next border would live on the stack, and reading the cell back as a whole after a
  // store to one coordinate stalls store forwarding on every cell (perf annotate put about half of
  // the insertion's tracing there; BENCHMARKS.md has the A/B).
  int x = static_cast<int>(std::floor(from.x() / resolution));
  int y = static_cast<int>(std::floor(from.y() / resolution));
  ray_detail::Axis ax = ray_detail::StartAxis(x, from.x(), dir.x(), resolution);
  ray_detail::Axis ay = ray_detail::StartAxis(y, from.y(), dir.y(), resolution);
  double travelled = 0.0;
  while (true) {
    const double border = std::min(ax.next, ay.next);  // the next border, on either axis
    const double exit = std::min(border, length);
    if (exit > travelled && !visit(RayCell{LatticeCell(x, y), exit - travelled, exit})) return;
    if (border >= length) return;
    travelled = exit;
    // Exactly through a corner both axes step, and the cells it only touches are skipped.
    const bool step_x = ax.next <= ay.next, step_y = ay.next <= ax.next;
    x = step_x ? x + ax.step : x;
    ax.next = step_x ? ax.next + ax.spacing : ax.next;
    y = step_y ? y + ay.step : y;
    ay.next = step_y ? ay.next + ay.spacing : ay.next;
  }
}

template <typename Lookup>
double PenetrationModel::BeamLogLikelihood(const Lookup& lookup, const Eigen::Vector2d& origin,
                                           const Eigen::Vector2d& direction, double range, double range_max,
                                           double resolution) const {
  const double sigma = options_.range_sigma;
  const double window = options_.window_sigmas * sigma;
  const double reach = range + window;
  double log_survival = 0.0;  // log of the probability that the beam got this far
  double density = 0.0;       // Σ P(stop in j) N(z; r_j, σ²)
  const double norm = 1.0 / (std::sqrt(2.0 * M_PI) * sigma);
  ForEachRayCell(origin, origin + reach * direction, resolution, [&](const RayCell& rc) {
    // log P(pass the cell) = -x / ρ exactly; the stop probability is needed only near the reading.
    const double optical_depth = rc.length / MeanFreePath(lookup(rc.cell));
    if (rc.exit_distance >= range - window) {
      // The beam stops somewhere in this cell; take the middle of the crossing as its range.
      const double r = rc.exit_distance - 0.5 * rc.length;
      const double z = (range - r) / sigma;
      density += std::exp(log_survival - 0.5 * z * z) * -std::expm1(-optical_depth) * norm;
    }
    log_survival -= optical_depth;
    return log_survival >= -50.0;  // below, nothing gets through any more
  });
  const double uniform = 1.0 / range_max;
  return std::log((1.0 - options_.unexplained_fraction) * density + options_.unexplained_fraction * uniform);
}

template <typename Add>
void PenetrationModel::InsertHit(const Add& add, const Eigen::Vector2d& origin, const Eigen::Vector2d& end,
                                 double resolution) const {
  // Each cell is added when the next one comes, so that the last one (the reading's) gets the stop.
  bool any = false;
  RayCell previous{LatticeCell::Zero(), 0.0, 0.0};
  ForEachRayCell(origin, end, resolution, [&](const RayCell& rc) {
    if (any) add(previous.cell, CellEvidence{static_cast<float>(previous.length), 0.0f});
    previous = rc;
    any = true;
    return true;
  });
  if (any) add(previous.cell, CellEvidence{static_cast<float>(previous.length), 1.0f});
}

template <typename Add>
void PenetrationModel::InsertPass(const Add& add, const Eigen::Vector2d& origin, const Eigen::Vector2d& end,
                                  double resolution) const {
  ForEachRayCell(origin, end, resolution, [&](const RayCell& rc) {
    add(rc.cell, CellEvidence{static_cast<float>(rc.length), 0.0f});
    return true;
  });
}

}  // namespace sar_slam::core
