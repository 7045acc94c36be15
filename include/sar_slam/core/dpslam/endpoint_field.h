// The scan matcher's view of one particle's map, and the search over it: what the flat filter's
// improved proposal (dpslam_filter_impl.h) and the hierarchical filter's drift proposal
// (hierarchical_dpslam.cpp) both climb.
//  - EndpointField: the endpoint field of a view of the shared grid, cached per cell;
//  - MatchPoints: the beam ends a scan is matched by;
//  - LogFieldTotal: the floored log field summed over those ends at a pose;
//  - HillClimb: the six-move hill climbing with halved steps.
#pragma once

#include "sar_slam/core/dpslam/cell_table.h"
#include "sar_slam/core/dpslam/floored_log_sum.h"
#include "sar_slam/core/dpslam/scan_evidence.h"
#include "sar_slam/core/geometry/pose2d.h"
#include "sar_slam/core/sensors/laser_scan.h"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace sar_slam::core {

/// The farthest an endpoint field looks for an obstacle, in cells each way.
inline constexpr int kMaxEndpointFieldReach = 8;

/// What one scan matching reads of a particle's map, cached: a climb evaluates the same endpoints'
/// neighbourhoods dozens of times, and each lookup in the shared grid walks the cell's entries. Two
/// levels: a cell's stop ratio (one grid lookup), and the endpoint field at a cell centre (the best
/// Gaussian of the obstacle cells within `reach` cells each way). Dense windows over the box
/// [min, max] of cells hold them (kept by the caller from one matching to the next); cells outside
/// go to hash tables. `Grid` is AncestryGrid or the map-copy baseline's store (dpslam_filter.h).
template <typename Grid>
class EndpointField {
 public:
  static constexpr int kMaxReach = kMaxEndpointFieldReach;

  /// `grid`, `view` and the windows must outlive the field. @throws std::invalid_argument unless
  /// 1 <= reach <= kMaxReach.
  EndpointField(const Grid& grid, const typename Grid::View& view, double resolution, CellWindow<float>& ratio_window,
                CellWindow<float>& field_window, const LatticeCell& min, const LatticeCell& max, int reach,
                double sigma)
      : grid_(grid),
        view_(view),
        resolution_(resolution),
        ratio_window_(ratio_window),
        field_window_(field_window),
        ratios_(64),
        fields_(64),
        reach_(reach) {
    if (reach < 1 || reach > kMaxReach) throw std::invalid_argument("EndpointField: reach out of range");
    // The ratios of the fields' neighbours too.
    ratio_window_.Reset(min.x() - reach, min.y() - reach, max.x() - min.x() + 1 + 2 * reach,
                        max.y() - min.y() + 1 + 2 * reach);
    field_window_.Reset(min.x(), min.y(), max.x() - min.x() + 1, max.y() - min.y() + 1);
    for (int d = 0; d <= 2 * reach * reach; ++d) {
      neighbour_weight_[d] = static_cast<float>(std::exp(-d * resolution * resolution / (2.0 * sigma * sigma)));
    }
  }

  /// The endpoint field at `p`: bilinear between the four cell centres around it.
  double Field(const Eigen::Vector2d& p) {
    const double gx = p.x() / resolution_ - 0.5, gy = p.y() / resolution_ - 0.5;  // centres at (i + 0.5) res
    // floor() without a call (the build targets plain x86-64, which has no rounding instruction).
    const int tx = static_cast<int>(gx), ty = static_cast<int>(gy);
    const int x0 = tx - (gx < tx ? 1 : 0), y0 = ty - (gy < ty ? 1 : 0);
    const double fx = gx - x0, fy = gy - y0;
    float f[4];
    if (!field_window_.FindBlock(x0, y0, f)) {
      f[0] = CentreField(x0, y0);
      f[1] = CentreField(x0 + 1, y0);
      f[2] = CentreField(x0, y0 + 1);
      f[3] = CentreField(x0 + 1, y0 + 1);
    }
    return (1 - fy) * ((1 - fx) * f[0] + fx * f[1]) + fy * ((1 - fx) * f[2] + fx * f[3]);
  }

 private:
  float Ratio(int x, int y) {
    const auto compute = [&] { return static_cast<float>(StopRatio(grid_.Find(view_, LatticeCell(x, y)), resolution_)); };
    return ratio_window_.Contains(x, y) ? ratio_window_.GetOrCompute(x, y, compute) : ratios_.GetOrCompute(x, y, compute);
  }

  float CentreField(int x, int y) {
    const auto compute = [&] {
      float best = 0.0f;
      for (int dy = -reach_; dy <= reach_; ++dy) {
        for (int dx = -reach_; dx <= reach_; ++dx) {
          if (Ratio(x + dx, y + dy) >= kObstacleRatio) best = std::max(best, neighbour_weight_[dx * dx + dy * dy]);
        }
      }
      return best;
    };
    return field_window_.Contains(x, y) ? field_window_.GetOrCompute(x, y, compute) : fields_.GetOrCompute(x, y, compute);
  }

  const Grid& grid_;
  const typename Grid::View& view_;
  double resolution_;
  CellWindow<float>& ratio_window_;
  CellWindow<float>& field_window_;
  CellTable<float> ratios_, fields_;  // outside the windows
  int reach_;
  // The field of an obstacle whose cell is (dx, dy) away, by dx^2 + dy^2.
  float neighbour_weight_[2 * kMaxReach * kMaxReach + 1];
};

/// The box of cells an EndpointField's windows cover: the points added (world, m), and a margin
/// around them for the climb to move in.
class CellBox {
 public:
  explicit CellBox(const Eigen::Vector2d& first) : lo_(first), hi_(first) {}
  void Add(const Eigen::Vector2d& p) {
    lo_ = lo_.cwiseMin(p);
    hi_ = hi_.cwiseMax(p);
  }
  /// The corner cells with `margin` m on every side.
  LatticeCell Min(double margin, double resolution) const {
    return ((lo_ - Eigen::Vector2d(margin, margin)) / resolution).array().floor().cast<int>();
  }
  LatticeCell Max(double margin, double resolution) const {
    return ((hi_ + Eigen::Vector2d(margin, margin)) / resolution).array().floor().cast<int>();
  }

 private:
  Eigen::Vector2d lo_, hi_;
};

/// The beam ends a scan is matched by, in the laser frame: every `stride`-th usable hit.
inline std::vector<Eigen::Vector2d> MatchPoints(const LaserScan& scan, const ScanUse& use, int stride) {
  const double usable = use.Usable(scan);
  std::vector<Eigen::Vector2d> points;
  for (std::size_t i = 0; i < scan.ranges.size(); i += static_cast<std::size_t>(stride)) {
    const float r = scan.ranges[i];
    if (ClassifyRange(r, scan.range_min, scan.range_max) != BeamKind::kHit || r > usable) continue;
    const double angle = scan.BeamAngle(i);
    points.emplace_back(r * std::cos(angle), r * std::sin(angle));
  }
  return points;
}

/// Calls f(end) with each of `points` (laser frame) put into the world at the base pose `base`.
template <typename F>
void ForEachMatchPoint(const Pose2D& base, const std::vector<Eigen::Vector2d>& points, const Pose2D& mount, F&& f) {
  const Pose2D sensor = base * mount;
  const double c = std::cos(sensor.theta), s = std::sin(sensor.theta);
  for (const Eigen::Vector2d& p : points) f(Eigen::Vector2d(sensor.x + c * p.x() - s * p.y(), sensor.y + s * p.x() + c * p.y()));
}

/// The sum over `points` at `base` of max(log field, floor).
template <typename Field>
double LogFieldTotal(Field& field, const Pose2D& base, const std::vector<Eigen::Vector2d>& points, const Pose2D& mount,
                     double floor) {
  FlooredLogSum log_field(floor);
  ForEachMatchPoint(base, points, mount, [&](const Eigen::Vector2d& end) { log_field.Add(field.Field(end)); });
  return log_field.Total();
}

/// Hill climbing of `objective` (Pose2D -> double) from `start` over the six axis moves of
/// `linear` and `angular`: the best improving move is taken (never straight back), and the steps
/// are halved when none improves, `refinements` times, within `max_iterations` moves.
template <typename Objective>
Pose2D HillClimb(const Objective& objective, const Pose2D& start, double linear, double angular, int refinements,
                 int max_iterations) {
  Pose2D pose = start;
  double score = objective(pose);
  int halvings = 0, iterations = 0;
  int last_move = -1;  // the move just taken: its opposite leads back to a worse pose
  while (halvings <= refinements && iterations < max_iterations) {
    const Pose2D moves[6] = {{linear, 0, 0}, {-linear, 0, 0}, {0, linear, 0}, {0, -linear, 0}, {0, 0, angular}, {0, 0, -angular}};
    Pose2D best_pose = pose;
    double best_score = score;
    int best_move = -1;
    for (int k = 0; k < 6; ++k) {
      if (last_move >= 0 && k == (last_move ^ 1)) continue;
      const Pose2D candidate(pose.x + moves[k].x, pose.y + moves[k].y, NormalizeAngle(pose.theta + moves[k].theta));
      const double s = objective(candidate);
      if (s > best_score) {
        best_score = s;
        best_pose = candidate;
        best_move = k;
      }
    }
    ++iterations;
    last_move = best_move;
    if (best_score > score) {
      pose = best_pose;
      score = best_score;
    } else {
      linear /= 2.0;
      angular /= 2.0;
      ++halvings;
    }
  }
  return pose;
}

}  // namespace sar_slam::core
