#include "sar_slam/core/grid/occupancy_grid.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sar_slam::core {

namespace {

// A growing grid adds this many cells beyond what is needed on each side it grows, so that a
// robot driving along a corridor does not reallocate the grid on every scan.
constexpr int kGrowthMarginCells = 64;

int FloorToInt(double v) { return static_cast<int>(std::floor(v)); }

}  // namespace

OccupancyGrid::OccupancyGrid(const GridOptions& options) : options_(options) {
  const Status status = options_.Validate();
  if (!status.ok()) throw std::invalid_argument("invalid grid options: " + status.message());
  if (options_.fixed_size) {
    origin_ = Eigen::Vector2d(options_.origin_x, options_.origin_y);
    width_ = static_cast<int>(std::ceil(options_.width_m / options_.resolution - 1e-9));
    height_ = static_cast<int>(std::ceil(options_.height_m / options_.resolution - 1e-9));
    const std::size_t n = static_cast<std::size_t>(width_) * height_;
    log_odds_.assign(n, 0.0f);
    observed_.assign(n, 0);
    last_scan_.assign(n, 0);
  }
}

CellIndex OccupancyGrid::WorldToCell(const Eigen::Vector2d& point) const {
  const Eigen::Vector2d rel = (point - origin_) / options_.resolution;
  return {FloorToInt(rel.x()), FloorToInt(rel.y())};
}

Eigen::Vector2d OccupancyGrid::CellCenter(const CellIndex& cell) const {
  return origin_ + (cell.cast<double>() + Eigen::Vector2d(0.5, 0.5)) * options_.resolution;
}

bool OccupancyGrid::Contains(const CellIndex& cell) const {
  return cell.x() >= 0 && cell.y() >= 0 && cell.x() < width_ && cell.y() < height_;
}

float OccupancyGrid::LogOdds(const CellIndex& cell) const {
  return Contains(cell) ? log_odds_[Index(cell)] : 0.0f;
}

bool OccupancyGrid::Observed(const CellIndex& cell) const {
  return Contains(cell) && observed_[Index(cell)] != 0;
}

double OccupancyGrid::Probability(const CellIndex& cell) const {
  if (!Observed(cell)) return 0.5;
  return 1.0 - 1.0 / (1.0 + std::exp(static_cast<double>(log_odds_[Index(cell)])));
}

CellState OccupancyGrid::State(const CellIndex& cell) const {
  if (!Observed(cell)) return CellState::kUnknown;
  const double p = Probability(cell);
  if (p > options_.occupied_threshold) return CellState::kOccupied;
  if (p < options_.free_threshold) return CellState::kFree;
  return CellState::kUnknown;
}

bool OccupancyGrid::Update(const CellIndex& cell, float delta) {
  CellIndex c = cell;
  if (!Contains(c)) {
    if (options_.fixed_size) return false;
    const Eigen::Vector2d p = CellCenter(c);
    EnsureContains(p, p);
    c = WorldToCell(p);  // growing may have moved the origin
  }
  float& l = log_odds_[Index(c)];
  l = std::clamp(l + delta, static_cast<float>(options_.log_odds_min), static_cast<float>(options_.log_odds_max));
  observed_[Index(c)] = 1;
  return true;
}

void OccupancyGrid::EnsureContains(const Eigen::Vector2d& min, const Eigen::Vector2d& max) {
  if (options_.fixed_size) return;
  // Work on the global lattice (cells of size resolution aligned to the world origin), so growing
  // never shifts existing cells by a fraction of a cell.
  const double r = options_.resolution;
  const CellIndex lo(FloorToInt(min.x() / r), FloorToInt(min.y() / r));
  const CellIndex hi(FloorToInt(max.x() / r) + 1, FloorToInt(max.y() / r) + 1);  // exclusive
  const CellIndex cur_lo(static_cast<int>(std::lround(origin_.x() / r)), static_cast<int>(std::lround(origin_.y() / r)));
  const CellIndex cur_hi = cur_lo + CellIndex(width_, height_);
  if (width_ > 0 && lo.x() >= cur_lo.x() && lo.y() >= cur_lo.y() && hi.x() <= cur_hi.x() && hi.y() <= cur_hi.y()) {
    return;
  }
  CellIndex new_lo = width_ > 0 ? cur_lo : lo;
  CellIndex new_hi = width_ > 0 ? cur_hi : hi;
  for (int axis = 0; axis < 2; ++axis) {
    if (lo[axis] < new_lo[axis] || width_ == 0) new_lo[axis] = lo[axis] - kGrowthMarginCells;
    if (hi[axis] > new_hi[axis] || width_ == 0) new_hi[axis] = hi[axis] + kGrowthMarginCells;
  }
  Resize(new_lo, new_hi);
}

void OccupancyGrid::Resize(const CellIndex& new_lo, const CellIndex& new_hi) {
  const double r = options_.resolution;
  const CellIndex old_lo(static_cast<int>(std::lround(origin_.x() / r)), static_cast<int>(std::lround(origin_.y() / r)));
  const int new_width = new_hi.x() - new_lo.x();
  const int new_height = new_hi.y() - new_lo.y();
  const std::size_t n = static_cast<std::size_t>(new_width) * new_height;
  std::vector<float> log_odds(n, 0.0f);
  std::vector<std::uint8_t> observed(n, 0);
  std::vector<std::uint32_t> last_scan(n, 0);
  const CellIndex shift = old_lo - new_lo;
  for (int row = 0; row < height_; ++row) {
    const std::size_t src = static_cast<std::size_t>(row) * width_;
    const std::size_t dst = static_cast<std::size_t>(row + shift.y()) * new_width + shift.x();
    std::copy_n(log_odds_.begin() + src, width_, log_odds.begin() + dst);
    std::copy_n(observed_.begin() + src, width_, observed.begin() + dst);
    std::copy_n(last_scan_.begin() + src, width_, last_scan.begin() + dst);
  }
  log_odds_.swap(log_odds);
  observed_.swap(observed);
  last_scan_.swap(last_scan);
  width_ = new_width;
  height_ = new_height;
  origin_ = new_lo.cast<double>() * r;
}

template <typename Visit>
void OccupancyGrid::Trace(const CellIndex& from, const CellIndex& to, Visit&& visit) const {
  // Bresenham's line algorithm over cells (all octants).
  int x = from.x(), y = from.y();
  const int dx = std::abs(to.x() - x), dy = -std::abs(to.y() - y);
  const int sx = x < to.x() ? 1 : -1, sy = y < to.y() ? 1 : -1;
  int err = dx + dy;
  while (x != to.x() || y != to.y()) {
    visit(CellIndex(x, y));
    const int e2 = 2 * err;
    if (e2 >= dy) {
      err += dy;
      x += sx;
    }
    if (e2 <= dx) {
      err += dx;
      y += sy;
    }
  }
}

OccupancyGrid::InsertStats OccupancyGrid::InsertScan(const std::vector<Beam>& beams) {
  InsertStats stats;
  // Resolve what each beam does: where its free ray ends and whether that end is an obstacle.
  struct Ray {
    Eigen::Vector2d origin, end;
    bool hit;
  };
  std::vector<Ray> rays;
  rays.reserve(beams.size());
  const double usable = options_.max_usable_range;
  for (const Beam& beam : beams) {
    const Eigen::Vector2d direction =
        beam.range > 0.0 ? Eigen::Vector2d((beam.end - beam.origin) / beam.range) : Eigen::Vector2d::Zero();
    if (beam.kind == BeamKind::kHit && (usable <= 0.0 || beam.range <= usable)) {
      rays.push_back({beam.origin, beam.end, true});
      ++stats.hits;
    } else if (beam.kind == BeamKind::kHit || beam.kind == BeamKind::kNoReturn) {
      // Free as far as the beam is known to have travelled, up to the clearing limit.
      double clear = beam.kind == BeamKind::kHit ? usable : std::min(beam.range, options_.no_return_clear_distance);
      if (usable > 0.0) clear = std::min(clear, usable);
      if (clear > 0.0) rays.push_back({beam.origin, beam.origin + clear * direction, false});
      ++stats.cleared_only;
    } else {
      ++stats.ignored;
    }
  }
  if (rays.empty()) return stats;

  if (!options_.fixed_size) {
    Eigen::Vector2d lo = rays.front().origin, hi = rays.front().origin;
    for (const Ray& ray : rays) {
      lo = lo.cwiseMin(ray.end).cwiseMin(ray.origin);
      hi = hi.cwiseMax(ray.end).cwiseMax(ray.origin);
    }
    EnsureContains(lo, hi);
  }

  ++scan_counter_;
  if (scan_counter_ == 0) {  // wrapped after 2^32 scans: restart the marks
    std::fill(last_scan_.begin(), last_scan_.end(), 0u);
    scan_counter_ = 1;
  }
  const float hit = static_cast<float>(options_.log_odds_hit);
  const float miss = static_cast<float>(options_.log_odds_miss);
  auto touch = [&](const CellIndex& cell, float delta) {
    if (!Contains(cell)) {
      ++stats.outside;
      return;
    }
    const std::size_t i = Index(cell);
    if (last_scan_[i] == scan_counter_) return;
    last_scan_[i] = scan_counter_;
    float& l = log_odds_[i];
    l = std::clamp(l + delta, static_cast<float>(options_.log_odds_min), static_cast<float>(options_.log_odds_max));
    observed_[i] = 1;
  };
  // Hits first, so that a cell both hit and crossed by another beam of the same scan counts as hit.
  for (const Ray& ray : rays) {
    if (ray.hit) touch(WorldToCell(ray.end), hit);
  }
  for (const Ray& ray : rays) {
    const CellIndex end = WorldToCell(ray.end);
    Trace(WorldToCell(ray.origin), end, [&](const CellIndex& cell) { touch(cell, miss); });
    if (!ray.hit) touch(end, miss);
  }
  return stats;
}

MapData OccupancyGrid::ToMapData() const {
  MapData map;
  map.resolution = options_.resolution;
  map.origin = Eigen::Vector3d(origin_.x(), origin_.y(), 0.0);
  map.width = width_;
  map.height = height_;
  map.cells.assign(static_cast<std::size_t>(width_) * height_, kMapUnknown);
  for (int row = 0; row < height_; ++row) {
    for (int col = 0; col < width_; ++col) {
      const CellIndex cell(col, row);
      if (!Observed(cell)) continue;
      switch (State(cell)) {
        case CellState::kOccupied:
          map.at(col, row) = kMapOccupied;
          break;
        case CellState::kFree:
          map.at(col, row) = kMapFree;
          break;
        case CellState::kUnknown:
          map.at(col, row) = static_cast<std::int8_t>(std::lround(100.0 * Probability(cell)));
          break;
      }
    }
  }
  return map;
}

std::size_t OccupancyGrid::CountCells(CellState state) const {
  std::size_t n = 0;
  for (int row = 0; row < height_; ++row) {
    for (int col = 0; col < width_; ++col) {
      if (State(CellIndex(col, row)) == state) ++n;
    }
  }
  return n;
}

}  // namespace sar_slam::core
