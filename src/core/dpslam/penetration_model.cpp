#include "sar_slam/core/dpslam/penetration_model.h"

#include <stdexcept>

namespace sar_slam::core {

std::vector<RayCell> TraverseRay(const Eigen::Vector2d& from, const Eigen::Vector2d& to, double resolution) {
  std::vector<RayCell> out;
  ForEachRayCell(from, to, resolution, [&](const RayCell& rc) {
    out.push_back(rc);
    return true;
  });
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
