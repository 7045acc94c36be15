#include "sar_slam/core/sim/sim_world.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sar_slam::core {
namespace {

// Distance from p to segment s.
double DistanceToSegment(const Eigen::Vector2d& p, const Segment& s) {
  const Eigen::Vector2d e = s.b - s.a;
  const double len2 = e.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - s.a).dot(e) / len2, 0.0, 1.0) : 0.0;
  return (s.a + t * e - p).norm();
}

// Offsets texture coordinates of parallel walls against each other, so two walls facing each
// other across a corridor do not show the same pattern.
constexpr double kParallelWallTextureShift = 3.7;

}  // namespace

int SimWorld::AddTexturedMaterial(Texture texture) {
  textures_.push_back(std::move(texture));
  Material m;
  m.texture = static_cast<int>(textures_.size()) - 1;
  materials_.push_back(m);
  return static_cast<int>(materials_.size()) - 1;
}

int SimWorld::AddColourMaterial(const cv::Vec3f& bgr) {
  Material m;
  m.colour = bgr;
  materials_.push_back(m);
  return static_cast<int>(materials_.size()) - 1;
}

void SimWorld::AddBox(const Eigen::Vector2d& centre, double yaw, double size_x, double size_y, double height,
                      SurfaceKind kind, int material, int object) {
  const Pose2D pose(centre.x(), centre.y(), yaw);
  const double hx = size_x / 2.0, hy = size_y / 2.0;
  const Eigen::Vector2d corners[4] = {pose * Eigen::Vector2d(-hx, -hy), pose * Eigen::Vector2d(hx, -hy),
                                      pose * Eigen::Vector2d(hx, hy), pose * Eigen::Vector2d(-hx, hy)};
  double u = 0.0;
  for (int i = 0; i < 4; ++i) {
    Face f;
    f.segment = {corners[i], corners[(i + 1) % 4]};
    f.height = height;
    f.kind = kind;
    f.material = material;
    f.u_at_a = u;
    f.object = object;
    faces_.push_back(f);
    u += (corners[(i + 1) % 4] - corners[i]).norm();
  }
}

std::size_t SimWorld::AddWallsFromMap(const MapData& map, double height, int material, int occupied_value) {
  const std::size_t before = faces_.size();
  auto occupied = [&](int c, int r) {
    return c >= 0 && r >= 0 && c < map.width && r < map.height && map.at(c, r) >= occupied_value;
  };
  const double res = map.resolution, ox = map.origin.x(), oy = map.origin.y();
  auto add = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b, double u0) {
    Face f;
    f.segment = {a, b};
    f.height = height;
    f.kind = SurfaceKind::kWall;
    f.material = material;
    f.u_at_a = u0;
    faces_.push_back(f);
  };
  // Horizontal boundaries: the line y = oy + j res between rows j-1 and j; a run of columns where
  // exactly one side is occupied becomes one face.
  for (int j = 0; j <= map.height; ++j) {
    int start = -1;
    for (int c = 0; c <= map.width; ++c) {
      const bool edge = c < map.width && occupied(c, j - 1) != occupied(c, j);
      if (edge && start < 0) start = c;
      if (!edge && start >= 0) {
        const double y = oy + j * res, x0 = ox + start * res;
        add({x0, y}, {ox + c * res, y}, x0 + kParallelWallTextureShift * y);
        start = -1;
      }
    }
  }
  for (int i = 0; i <= map.width; ++i) {
    int start = -1;
    for (int r = 0; r <= map.height; ++r) {
      const bool edge = r < map.height && occupied(i - 1, r) != occupied(i, r);
      if (edge && start < 0) start = r;
      if (!edge && start >= 0) {
        const double x = ox + i * res, y0 = oy + start * res;
        add({x, y0}, {x, oy + r * res}, y0 + kParallelWallTextureShift * x);
        start = -1;
      }
    }
  }
  return faces_.size() - before;
}

std::vector<WorldHit> SimWorld::CastAll(const Eigen::Vector2d& origin, double angle, double max_range) const {
  const Eigen::Vector2d d(std::cos(angle), std::sin(angle));
  std::vector<WorldHit> hits;
  for (const Face& f : faces_) {
    // origin + t d = a + s (b - a), t >= 0, s in [0, 1] (2-D cross products).
    const Eigen::Vector2d e = f.segment.b - f.segment.a;
    const double denom = d.x() * e.y() - d.y() * e.x();
    if (std::abs(denom) < 1e-12) continue;  // parallel: a grazing ray sees no surface
    const Eigen::Vector2d w = f.segment.a - origin;
    const double t = (w.x() * e.y() - w.y() * e.x()) / denom;
    const double s = (w.x() * d.y() - w.y() * d.x()) / denom;
    if (t < 0.0 || s < 0.0 || s > 1.0 || t >= max_range) continue;
    WorldHit h;
    h.range = t;
    h.height = f.height;
    h.material = f.material;
    Eigen::Vector2d n(-e.y(), e.x());
    n.normalize();
    // Seen from the side of the left-hand normal n, u (along a -> b) runs to the viewer's left and
    // would print text mirrored, so it is negated there; from the other side it runs to the right.
    const bool left_side = n.dot(d) < 0.0;
    h.normal = left_side ? n : Eigen::Vector2d(-n);
    h.u = (left_side ? -1.0 : 1.0) * (f.u_at_a + s * e.norm());
    h.kind = f.kind;
    h.object = f.object;
    hits.push_back(h);
  }
  for (const Cylinder& c : cylinders_) {
    // |origin + t d - centre|² = r²: t² + 2 b t + k = 0 with b = d·(origin - centre).
    const Eigen::Vector2d m = origin - c.centre;
    const double b = d.dot(m), k = m.squaredNorm() - c.radius * c.radius;
    const double disc = b * b - k;
    if (disc < 0.0) continue;
    const double root = std::sqrt(disc);
    const double t = (-b - root >= 0.0) ? -b - root : -b + root;  // the far side when inside
    if (t < 0.0 || t >= max_range) continue;
    WorldHit h;
    h.range = t;
    h.height = c.height;
    h.material = c.material;
    const Eigen::Vector2d p = m + t * d;
    h.u = (std::atan2(p.y(), p.x()) + M_PI) * c.radius;
    h.normal = p.normalized();
    if (h.normal.dot(d) > 0.0) h.normal = -h.normal;
    h.kind = c.kind;
    h.object = c.object;
    hits.push_back(h);
  }
  std::sort(hits.begin(), hits.end(), [](const WorldHit& a, const WorldHit& b) { return a.range < b.range; });
  return hits;
}

std::optional<WorldHit> SimWorld::CastAtHeight(const Eigen::Vector2d& origin, double angle, double max_range,
                                               double min_height) const {
  for (const WorldHit& h : CastAll(origin, angle, max_range)) {
    if (h.height > min_height) return h;
  }
  return std::nullopt;
}

double SimWorld::Clearance(const Eigen::Vector2d& point, double min_height) const {
  double best = std::numeric_limits<double>::infinity();
  for (const Face& f : faces_) {
    if (f.height > min_height) best = std::min(best, DistanceToSegment(point, f.segment));
  }
  for (const Cylinder& c : cylinders_) {
    if (c.height > min_height) best = std::min(best, std::max(0.0, (point - c.centre).norm() - c.radius));
  }
  return best;
}

LaserScan SimulateScan(const SimWorld& world, const Pose2D& sensor_pose, const LaserProfile& profile,
                       double laser_height, double stamp, std::mt19937_64* rng) {
  LaserScan scan = profile.EmptyScan(stamp);
  std::normal_distribution<double> unit(0.0, 1.0);
  const double cos_dropout = std::cos(profile.grazing_dropout_angle);
  for (int i = 0; i < profile.beams; ++i) {
    const double angle = sensor_pose.theta + profile.angle_min + i * profile.angle_increment;
    const auto hit = world.CastAtHeight(sensor_pose.translation(), angle, profile.range_max, laser_height);
    float& out = scan.ranges[static_cast<std::size_t>(i)];
    // cos(incidence) = |beam · normal|; past the dropout angle it is below cos(dropout angle).
    const Eigen::Vector2d beam(std::cos(angle), std::sin(angle));
    if (!hit || std::abs(beam.dot(hit->normal)) < cos_dropout) {
      out = std::numeric_limits<float>::infinity();
      continue;
    }
    if (hit->range < profile.range_min) {
      out = -std::numeric_limits<float>::infinity();
      continue;
    }
    double r = hit->range;
    if (rng != nullptr && profile.range_noise_fraction > 0.0) r += unit(*rng) * profile.range_noise_fraction * r;
    out = static_cast<float>(r);
  }
  return scan;
}

}  // namespace sar_slam::core
