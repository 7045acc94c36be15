#include "sar_slam/core/dpslam/local_scan_matcher.h"
#include "sar_slam/core/dpslam/clipped_information.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

namespace sar_slam::core {

const OptionSchema<LocalScanMatcherOptions>& LocalScanMatcherOptions::Schema() {
  using O = LocalScanMatcherOptions;
  static const OptionSchema<O> schema =
      OptionSchema<O>()
          .Bool("enabled", &O::enabled, "correct the odometry increment by matching each scan to the last scans")
          .Int("window_scans", &O::window_scans, Range::Closed(1, 1000), "scans in the local map")
          .Double("resolution", &O::resolution, Range::OpenClosed(0.0, 1.0), "cell of the likelihood field, m")
          .Double("sigma", &O::sigma, Range::OpenClosed(0.0, 1.0), "endpoint noise of the likelihood field, m")
          .Double("max_range", &O::max_range, Range::OpenClosed(0.0, 1000.0), "longer beams are not matched, m")
          .Int("beam_stride", &O::beam_stride, Range::Closed(1, 100), "match every n-th beam")
          .Double("search_linear", &O::search_linear, Range::Closed(0.0, 5.0), "half width of the search in x and y, m")
          .Double("search_angular", &O::search_angular, Range::Closed(0.0, 1.5), "half width of the search in heading, rad")
          .Double("linear_step", &O::linear_step, Range::OpenClosed(0.0, 1.0), "grid step of the search, m")
          .Double("angular_step", &O::angular_step, Range::OpenClosed(0.0, 0.5), "grid step of the search, rad")
          .Double("prior_linear_sigma", &O::prior_linear_sigma, Range::OpenClosed(0.0, 100.0),
                  "odometry error prior per step, m")
          .Double("prior_angular_sigma", &O::prior_angular_sigma, Range::OpenClosed(0.0, 100.0),
                  "odometry error prior per step, rad")
          .Double("min_score", &O::min_score, Range::Closed(0.0, 1.0),
                  "mean field value below which the odometry prediction is kept")
          .Int("min_points", &O::min_points, Range::Closed(1, 100000), "fewer usable beams keep the prediction");
  return schema;
}

namespace {

// Hill climbing from `best`: moves of `linear` and `angular` along each axis while one improves the
// objective, then the steps halved, four times.
template <typename Objective>
Pose2D Climb(const Objective& objective, Pose2D best, double linear, double angular) {
  double value = objective(best);
  for (int refinement = 0; refinement < 4; ++refinement, linear /= 2.0, angular /= 2.0) {
    // Every move strictly improves the objective; the bound only caps the work on a flat ridge.
    for (int moves_made = 0, moved = 1; moved != 0 && moves_made < 50; ++moves_made) {
      moved = 0;
      const Pose2D moves[6] = {{linear, 0, 0}, {-linear, 0, 0}, {0, linear, 0}, {0, -linear, 0}, {0, 0, angular}, {0, 0, -angular}};
      for (const Pose2D& m : moves) {
        const Pose2D candidate(best.x + m.x, best.y + m.y, best.theta + m.theta);
        const double v = objective(candidate);
        if (v > value) {
          value = v;
          best = candidate;
          moved = 1;
        }
      }
    }
  }
  return best;
}

}  // namespace

LocalScanMatcher::LocalScanMatcher(const LocalScanMatcherOptions& options, int threads)
    : options_(options), threads_(std::max(threads, 1)) {
  const Status status = options_.Validate();
  if (!status.ok()) throw std::invalid_argument("invalid local scan matcher options: " + status.message());
  kernel_half_ = static_cast<int>(std::ceil(3.0 * options_.sigma / options_.resolution));
}

double LocalScanMatcher::Field::Bilinear(const Eigen::Vector2d& p, double resolution) const {
  // Cell centres are at (i + 0.5) * resolution: interpolate between the four around p.
  const double gx = (p.x() - origin.x()) / resolution - 0.5, gy = (p.y() - origin.y()) / resolution - 0.5;
  const int x0 = static_cast<int>(std::floor(gx)), y0 = static_cast<int>(std::floor(gy));
  const double fx = gx - x0, fy = gy - y0;
  return (1 - fy) * ((1 - fx) * At(x0, y0) + fx * At(x0 + 1, y0)) + fy * ((1 - fx) * At(x0, y0 + 1) + fx * At(x0 + 1, y0 + 1));
}

void LocalScanMatcher::BuildField(const Pose2D& centre, double reach) {
  const double res = options_.resolution;
  Eigen::Vector2d lo = centre.translation() + Eigen::Vector2d::Constant(reach);
  Eigen::Vector2d hi = centre.translation() - Eigen::Vector2d::Constant(reach);
  for (const auto& scan : window_) {
    for (const Eigen::Vector2d& p : scan) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  lo = lo.cwiseMax(centre.translation() - Eigen::Vector2d::Constant(reach));
  hi = hi.cwiseMin(centre.translation() + Eigen::Vector2d::Constant(reach));
  const double margin = (kernel_half_ + 2) * res;
  field_.origin = Eigen::Vector2d(std::floor((lo.x() - margin) / res) * res, std::floor((lo.y() - margin) / res) * res);
  field_.width = std::max(0, static_cast<int>(std::ceil((hi.x() + margin - field_.origin.x()) / res)));
  field_.height = std::max(0, static_cast<int>(std::ceil((hi.y() + margin - field_.origin.y()) / res)));
  field_.values.assign(static_cast<std::size_t>(field_.width) * field_.height, 0.0f);
  // Each point stamps the Gaussian of its exact position (not of its cell's centre) on the cell
  // centres around it, so the field has no quantisation bias; cells keep the best stamp. The
  // Gaussian is separable: one factor per column and one per row. The rows are split into one band
  // per thread, each band written by its thread alone; a cell's maximum does not depend on the
  // order of its stamps, so the field is the same for any thread count.
  const double inv_two_sigma_sq = 1.0 / (2.0 * options_.sigma * options_.sigma);
  const int bands = std::max(1, std::min(threads_, field_.height));
#pragma omp parallel for schedule(static, 1) num_threads(bands)
  for (int band = 0; band < bands; ++band) {
    const int row_begin = static_cast<int>(static_cast<std::int64_t>(field_.height) * band / bands);
    const int row_end = static_cast<int>(static_cast<std::int64_t>(field_.height) * (band + 1) / bands);
    std::vector<double> gx(static_cast<std::size_t>(2 * kernel_half_ + 1)), gy(gx.size());
    for (const auto& scan : window_) {
      for (const Eigen::Vector2d& p : scan) {
        const int cx = static_cast<int>(std::floor((p.x() - field_.origin.x()) / res));
        const int cy = static_cast<int>(std::floor((p.y() - field_.origin.y()) / res));
        if (cx - kernel_half_ < 0 || cy - kernel_half_ < 0 || cx + kernel_half_ >= field_.width ||
            cy + kernel_half_ >= field_.height) {
          continue;  // outside the reach of any pose the search tries
        }
        const int dy_begin = std::max(-kernel_half_, row_begin - cy), dy_end = std::min(kernel_half_, row_end - 1 - cy);
        if (dy_begin > dy_end) continue;  // the point's rows lie in another band
        for (int d = -kernel_half_; d <= kernel_half_; ++d) {
          const double ddx = field_.origin.x() + (cx + d + 0.5) * res - p.x();
          const double ddy = field_.origin.y() + (cy + d + 0.5) * res - p.y();
          gx[static_cast<std::size_t>(d + kernel_half_)] = std::exp(-ddx * ddx * inv_two_sigma_sq);
          gy[static_cast<std::size_t>(d + kernel_half_)] = std::exp(-ddy * ddy * inv_two_sigma_sq);
        }
        for (int dy = dy_begin; dy <= dy_end; ++dy) {
          float* row = &field_.values[static_cast<std::size_t>(cy + dy) * field_.width];
          const double fy = gy[static_cast<std::size_t>(dy + kernel_half_)];
          for (int dx = -kernel_half_; dx <= kernel_half_; ++dx) {
            const float v = static_cast<float>(fy * gx[static_cast<std::size_t>(dx + kernel_half_)]);
            row[cx + dx] = std::max(row[cx + dx], v);
          }
        }
      }
    }
  }
}

double LocalScanMatcher::Score(const std::vector<Eigen::Vector2d>& points, const Pose2D& pose, bool interpolate) const {
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  const double res = options_.resolution;
  double sum = 0.0;
  for (const Eigen::Vector2d& p : points) {
    const Eigen::Vector2d w(pose.x + c * p.x() - s * p.y(), pose.y + s * p.x() + c * p.y());
    if (interpolate) {
      sum += field_.Bilinear(w, res);
    } else {
      sum += field_.At(static_cast<int>(std::floor((w.x() - field_.origin.x()) / res)),
                       static_cast<int>(std::floor((w.y() - field_.origin.y()) / res)));
    }
  }
  return points.empty() ? 0.0 : sum / static_cast<double>(points.size());
}

Eigen::Matrix3d LocalScanMatcher::ScanInformation(const std::vector<Eigen::Vector2d>& points, const Pose2D& pose) const {
  // Differences over one search step: wide enough to average out the bilinear field's kinks at the
  // cells' edges, narrow against the field's sigma.
  const Eigen::Vector3d h(options_.linear_step, options_.linear_step, options_.angular_step);
  const auto f = [&](const Eigen::Vector3d& d) {
    const Pose2D moved = pose * Pose2D(d.x(), d.y(), d.z());
    return std::log(std::max(Score(points, moved, true), 1e-12));
  };
  return ClippedInformation(f, h);
}

LocalMatchResult LocalScanMatcher::Update(const LaserScan& scan, const Pose2D& mount, const Pose2D& predicted,
                                          bool scan_top) {
  // The scan's hit points in the base frame: every beam for the window, every n-th for matching.
  std::vector<Eigen::Vector2d> all, matched;
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const float r = scan.ranges[i];
    if (ClassifyRange(r, scan.range_min, scan.range_max) != BeamKind::kHit || r > options_.max_range) continue;
    const double a = scan.BeamAngle(i);
    all.push_back(mount * Eigen::Vector2d(r * std::cos(a), r * std::sin(a)));
    if (i % static_cast<std::size_t>(options_.beam_stride) == 0) matched.push_back(all.back());
  }

  LocalMatchResult result{predicted, 0.0, false, predicted};
  if (options_.enabled && !window_.empty() && static_cast<int>(matched.size()) >= options_.min_points) {
    BuildField(predicted, options_.max_range + options_.search_linear + mount.translation().norm());
    // Exhaustive search weighted by the odometry prior (Olson 2009, section III).
    const double ls = options_.linear_step, as = options_.angular_step;
    const int nl = static_cast<int>(std::floor(options_.search_linear / ls));
    const int na = static_cast<int>(std::floor(options_.search_angular / as));
    const double inv_l2 = 1.0 / (options_.prior_linear_sigma * options_.prior_linear_sigma);
    const double inv_a2 = 1.0 / (options_.prior_angular_sigma * options_.prior_angular_sigma);
    const auto prior = [&](double dx, double dy, double da) {
      return std::exp(-0.5 * ((dx * dx + dy * dy) * inv_l2 + da * da * inv_a2));
    };
    // Headings in parallel, each with its best candidate; the first best in the sequential order
    // (heading, y, x) wins, as it would on one thread.
    std::vector<Pose2D> heading_best(static_cast<std::size_t>(2 * na + 1), predicted);
    std::vector<double> heading_value(heading_best.size(), -1.0);
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads_)
    for (int ia = -na; ia <= na; ++ia) {
      const std::size_t slot = static_cast<std::size_t>(ia + na);
      for (int iy = -nl; iy <= nl; ++iy) {
        for (int ix = -nl; ix <= nl; ++ix) {
          const Pose2D candidate(predicted.x + ix * ls, predicted.y + iy * ls, predicted.theta + ia * as);
          const double value = Score(matched, candidate, false) * prior(ix * ls, iy * ls, ia * as);
          if (value > heading_value[slot]) {
            heading_value[slot] = value;
            heading_best[slot] = candidate;
          }
        }
      }
    }
    Pose2D best = predicted;
    double best_value = -1.0;
    for (std::size_t slot = 0; slot < heading_best.size(); ++slot) {
      if (heading_value[slot] > best_value) {
        best_value = heading_value[slot];
        best = heading_best[slot];
      }
    }
    // Hill climbing on the interpolated field from the best grid pose.
    best = Climb(
        [&](const Pose2D& p) {
          return Score(matched, p, true) * prior(p.x - predicted.x, p.y - predicted.y, p.theta - predicted.theta);
        },
        best, ls / 2.0, as / 2.0);
    result.score = Score(matched, best, true);
    if (result.score >= options_.min_score) {
      result.pose = Pose2D(best.x, best.y, NormalizeAngle(best.theta));
      result.accepted = true;
      result.scan_top = result.pose;
      if (scan_top) {
        const Pose2D top = Climb([&](const Pose2D& p) { return Score(matched, p, true); }, best, ls / 2.0, as / 2.0);
        result.scan_top = Pose2D(top.x, top.y, NormalizeAngle(top.theta));
        result.information = ScanInformation(matched, result.scan_top);
      }
    }
  }

  for (Eigen::Vector2d& p : all) p = result.pose * p;
  window_.push_back(std::move(all));
  while (static_cast<int>(window_.size()) > options_.window_scans) window_.pop_front();
  return result;
}

void LocalScanMatcher::Save(BinaryWriter& out) const {
  out.Put<std::uint64_t>(window_.size());
  for (const auto& scan : window_) {
    out.Put<std::uint64_t>(scan.size());
    for (const Eigen::Vector2d& p : scan) {
      out.Put(p.x());
      out.Put(p.y());
    }
  }
}

Status LocalScanMatcher::Load(BinaryReader& in) {
  std::deque<std::vector<Eigen::Vector2d>> window(in.GetCount("local matcher window", 100000));
  for (auto& scan : window) {
    scan.resize(in.GetCount("local matcher points", 1u << 20));
    for (Eigen::Vector2d& p : scan) {
      p.x() = in.Get<double>("local matcher point");
      p.y() = in.Get<double>("local matcher point");
    }
  }
  if (in.failed()) return in.status();
  window_ = std::move(window);
  return Status::Ok();
}

}  // namespace sar_slam::core
