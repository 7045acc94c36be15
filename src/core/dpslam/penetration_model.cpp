#include "sar_slam/core/dpslam/penetration_model.h"

#include <limits>
#include <stdexcept>

namespace sar_slam::core {

std::vector<RayCell> TraverseRay(const Eigen::Vector2d& from, const Eigen::Vector2d& to, double resolution) {
  std::vector<RayCell> out;
  const Eigen::Vector2d delta = to - from;
  const double length = delta.norm();
  LatticeCell cell(static_cast<int>(std::floor(from.x() / resolution)), static_cast<int>(std::floor(from.y() / resolution)));
  if (length == 0.0) return out;
  const Eigen::Vector2d dir = delta / length;
  // Per axis: the step direction, the distance along the ray to the next cell border, and the
  // distance between borders.
  int step[2];
  double next[2], spacing[2];
  for (int a = 0; a < 2; ++a) {
    if (dir[a] > 0.0) {
      step[a] = 1;
      next[a] = ((cell[a] + 1) * resolution - from[a]) / dir[a];
      spacing[a] = resolution / dir[a];
    } else if (dir[a] < 0.0) {
      step[a] = -1;
      next[a] = (cell[a] * resolution - from[a]) / dir[a];
      spacing[a] = -resolution / dir[a];
    } else {
      step[a] = 0;
      next[a] = std::numeric_limits<double>::infinity();
      spacing[a] = std::numeric_limits<double>::infinity();
    }
  }
  double travelled = 0.0;
  while (true) {
    const int axis = next[0] < next[1] ? 0 : 1;
    const double exit = std::min(next[axis], length);
    if (exit > travelled) out.push_back({cell, exit - travelled, exit});
    if (next[axis] >= length) break;
    travelled = exit;
    if (next[0] == next[1]) {  // exactly through a corner: step both axes, skip the touched cells
      cell[0] += step[0];
      cell[1] += step[1];
      next[0] += spacing[0];
      next[1] += spacing[1];
    } else {
      cell[axis] += step[axis];
      next[axis] += spacing[axis];
    }
  }
  return out;
}

const OptionSchema<PenetrationModelOptions>& PenetrationModelOptions::Schema() {
  using O = PenetrationModelOptions;
  static const OptionSchema<O> schema =
      OptionSchema<O>()
          .Double("range_sigma", &O::range_sigma, Range::OpenClosed(0.0, 5.0),
                  "standard deviation of a range reading, metres")
          .Double("prior_distance", &O::prior_distance, Range::OpenClosed(0.0, 100.0),
                  "pseudo-distance (m) travelled through every cell: with prior_stops, an unknown cell's mean free path")
          .Double("prior_stops", &O::prior_stops, Range::OpenClosed(0.0, 100.0),
                  "pseudo-count of beams stopped in every cell")
          .Double("unexplained_fraction", &O::unexplained_fraction, Range::Open(0.0, 1.0),
                  "share of readings no map explains, spread uniformly over [0, range_max]")
          .Double("window_sigmas", &O::window_sigmas, Range::Closed(1.0, 10.0),
                  "cells within this many range_sigma of a reading are summed for its stop density");
  return schema;
}

PenetrationModel::PenetrationModel(const PenetrationModelOptions& options) : options_(options) {
  const Status status = options_.Validate();
  if (!status.ok()) throw std::invalid_argument("invalid penetration model options: " + status.message());
}

double PenetrationModel::MeanFreePath(const CellEvidence* evidence) const {
  const double d = options_.prior_distance + (evidence != nullptr ? evidence->distance : 0.0f);
  const double h = options_.prior_stops + (evidence != nullptr ? evidence->stops : 0.0f);
  return d / h;
}

}  // namespace sar_slam::core
