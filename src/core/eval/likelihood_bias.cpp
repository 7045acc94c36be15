#include "sar_slam/core/eval/likelihood_bias.h"

#include "sar_slam/core/dpslam/cell_table.h"
#include "sar_slam/core/dpslam/penetration_model.h"
#include "sar_slam/core/dpslam/scan_evidence.h"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace sar_slam::core {
namespace {

// Evidence summed in double, so that taking a scan's own share out again leaves the others' exactly.
using EvidenceTable = CellTable<Eigen::Vector2d>;  // (distance, stops)

void AddScan(const PenetrationModel& model, const MountedScan& scan, const Pose2D& pose,
             const LikelihoodBiasOptions& options, EvidenceTable* table) {
  InsertScanEvidence(
      model,
      [table](const LatticeCell& cell, const CellEvidence& delta) {
        table->GetOrCompute(cell.x(), cell.y(), [] { return Eigen::Vector2d::Zero().eval(); }) +=
            Eigen::Vector2d(delta.distance, delta.stops);
      },
      pose, scan.scan, scan.mount, options.filter.Use(), options.filter.resolution);
}

}  // namespace

std::string ToString(BiasMap map) {
  switch (map) {
    case BiasMap::kPast: return "past";
    case BiasMap::kLeaveOneOut: return "leave_one_out";
    case BiasMap::kLag: return "lag";
  }
  return "?";
}

Result<LikelihoodBias> MeasureLikelihoodBias(const std::vector<MountedScan>& scans, const std::vector<Pose2D>& poses,
                                             const LikelihoodBiasOptions& options) {
  if (scans.size() != poses.size()) {
    return Status::Error("likelihood bias: " + std::to_string(scans.size()) + " scans but " +
                         std::to_string(poses.size()) + " poses");
  }
  if (scans.size() < 2) return Status::Error("likelihood bias: needs at least two scans");
  if (!(options.step > 0.0)) return Status::Error("likelihood bias: the step must be above 0");
  const Status valid = options.filter.Validate();
  if (!valid.ok()) return Status::Error("likelihood bias: " + valid.message());
  const DpSlamOptions& filter = options.filter;
  const PenetrationModel model(filter.observation);

  // Scan k is weighed against the scans [0, map_end(k)), without its own evidence when it is one of them.
  const std::size_t n = scans.size();
  const auto map_end = [&](std::size_t k) -> std::size_t {
    switch (options.map) {
      case BiasMap::kPast: return k;
      case BiasMap::kLeaveOneOut: return n;
      case BiasMap::kLag: return std::min(n, k + 1 + options.lag);
    }
    return k;
  };
  EvidenceTable map(1u << 16);
  std::size_t inserted = 0;
  double slope_sum = 0.0, slope_sq = 0.0, curvature_sum = 0.0;
  LikelihoodBias bias;
  for (std::size_t k = 0; k < n; ++k) {
    for (; inserted < map_end(k); ++inserted) AddScan(model, scans[inserted], poses[inserted], options, &map);
    const bool own_inserted = k < inserted;
    if (inserted - (own_inserted ? 1 : 0) == 0) continue;  // no other scan in the map yet
    EvidenceTable own(1024);
    if (own_inserted) AddScan(model, scans[k], poses[k], options, &own);
    CellEvidence view;
    const auto lookup = [&](const LatticeCell& cell) -> const CellEvidence* {
      const Eigen::Vector2d* all = map.Find(cell.x(), cell.y());
      if (all == nullptr) return nullptr;
      const Eigen::Vector2d* mine = own.Find(cell.x(), cell.y());
      const Eigen::Vector2d others = mine == nullptr ? *all : Eigen::Vector2d(*all - *mine);
      if (others.x() <= 1e-9 && others.y() <= 1e-9) return nullptr;  // only this scan saw the cell
      view = CellEvidence{static_cast<float>(others.x()), static_cast<float>(others.y())};
      return &view;
    };
    const Pose2D& pose = poses[k];
    const double c = std::cos(pose.theta), s = std::sin(pose.theta);
    const auto weight = [&](double forward) {
      return ScanLogLikelihood(model, lookup, Pose2D(pose.x + c * forward, pose.y + s * forward, pose.theta),
                               scans[k].scan, scans[k].mount, filter.Use(), filter.weight_beam_stride,
                               filter.resolution) /
             filter.weight_gain;
    };
    const double ahead = weight(options.step), behind = weight(-options.step), here = weight(0.0);
    const double slope = (ahead - behind) / (2.0 * options.step);
    slope_sum += slope;
    slope_sq += slope * slope;
    curvature_sum += (ahead + behind - 2.0 * here) / (options.step * options.step);
    ++bias.scans;
  }
  if (bias.scans == 0) return Status::Error("likelihood bias: no scan had a map to be weighed against");
  const double count = static_cast<double>(bias.scans);
  bias.slope_mean = slope_sum / count;
  bias.slope_se = std::sqrt(std::max(0.0, slope_sq / count - bias.slope_mean * bias.slope_mean) / count);
  bias.curvature_mean = curvature_sum / count;
  return bias;
}

std::string FormatLikelihoodBias(const LikelihoodBiasOptions& options, const LikelihoodBias& bias) {
  std::string map = ToString(options.map);
  if (options.map == BiasMap::kLag) map += " " + std::to_string(options.lag);
  char line[256];
  std::snprintf(line, sizeof(line),
                "map %s: %zu scans, slope %+.2f per m (se %.2f), curvature %.0f per m^2, offset %+.2f mm",
                map.c_str(), bias.scans, bias.slope_mean, bias.slope_se, bias.curvature_mean, 1000.0 * bias.offset());
  return line;
}

}  // namespace sar_slam::core
