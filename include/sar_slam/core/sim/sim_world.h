// The simulator's 2.5-D world: vertical faces (walls from an occupancy map, debris, boxes) and
// upright cylinders, each with a height and a material, between a flat floor and a ceiling at the
// wall height. The laser casts a horizontal ray at its mount height; the stereo camera casts one
// horizontal ray per image column and resolves each pixel's height along it (stereo_render.h).
// Ranges are exact (line-segment and circle intersection in double precision) before any noise.
#pragma once

#include "sar_slam/core/geometry/pose2d.h"
#include "sar_slam/core/grid/map_data.h"
#include "sar_slam/core/sensors/laser_scan.h"
#include "sar_slam/core/sim/segment_world.h"
#include "sar_slam/core/sim/texture.h"

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <optional>
#include <random>
#include <vector>

namespace sar_slam::core {

enum class SurfaceKind { kWall, kDebris, kObject };

/// How a surface looks: a texture (index into SimWorld::textures()) or, when texture < 0, a plain
/// BGR colour.
struct Material {
  int texture = -1;
  cv::Vec3f colour{128.0f, 128.0f, 128.0f};
};

/// A vertical rectangle standing on the floor over segment a-b, `height` metres tall. Its texture
/// coordinate along the face is u_at_a + distance from a.
struct Face {
  Segment segment;
  double height = 0.0;
  SurfaceKind kind = SurfaceKind::kWall;
  int material = 0;
  double u_at_a = 0.0;
  int object = -1;  ///< index of the object of interest it belongs to, -1 for none
};

struct Cylinder {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double radius = 0.0;
  double height = 0.0;
  SurfaceKind kind = SurfaceKind::kObject;
  int material = 0;
  int object = -1;
};

/// Where a horizontal ray meets a surface.
struct WorldHit {
  double range = 0.0;  ///< along the ray, m
  double height = 0.0;  ///< top of the surface, m
  int material = 0;
  double u = 0.0;  ///< texture coordinate along the surface, m
  Eigen::Vector2d normal = Eigen::Vector2d::Zero();  ///< unit, facing the ray origin
  SurfaceKind kind = SurfaceKind::kWall;
  int object = -1;
};

class SimWorld {
 public:
  /// @return the index of the new material.
  int AddTexturedMaterial(Texture texture);
  int AddColourMaterial(const cv::Vec3f& bgr);

  void AddFace(const Face& face) { faces_.push_back(face); }
  /// A box of size_x by size_y (m) centred at `centre`, rotated by `yaw`, `height` tall: four faces.
  void AddBox(const Eigen::Vector2d& centre, double yaw, double size_x, double size_y, double height,
              SurfaceKind kind, int material, int object = -1);
  void AddCylinder(const Cylinder& cylinder) { cylinders_.push_back(cylinder); }

  /// Walls from an occupancy map: every boundary between a cell with value >= occupied_value and a
  /// cell that is not (or the outside of the map) becomes a face, merged into maximal straight runs,
  /// so a ray meets the occupied cells exactly where it enters the first one. The map's origin yaw
  /// must be 0 (the scene loader refuses others).
  /// @return the number of faces added.
  std::size_t AddWallsFromMap(const MapData& map, double height, int material, int occupied_value = 65);

  /// Every surface the ray from `origin` at `angle` meets within max_range, nearest first.
  std::vector<WorldHit> CastAll(const Eigen::Vector2d& origin, double angle, double max_range) const;
  /// The nearest surface taller than `min_height` (what a ray at that height meets first).
  std::optional<WorldHit> CastAtHeight(const Eigen::Vector2d& origin, double angle, double max_range,
                                       double min_height) const;
  /// Distance from `point` to the nearest surface taller than `min_height` (inf when there is none).
  double Clearance(const Eigen::Vector2d& point, double min_height) const;

  double wall_height = 2.5;   ///< and the ceiling's height, m
  int floor_material = -1;    ///< -1: plain grey
  int ceiling_material = -1;

  const std::vector<Face>& faces() const { return faces_; }
  const std::vector<Cylinder>& cylinders() const { return cylinders_; }
  const std::vector<Material>& materials() const { return materials_; }
  const std::vector<Texture>& textures() const { return textures_; }

 private:
  std::vector<Face> faces_;
  std::vector<Cylinder> cylinders_;
  std::vector<Material> materials_;
  std::vector<Texture> textures_;
};

/// The scan `profile` measures at `sensor_pose` with the beam plane `laser_height` above the floor:
/// surfaces lower than that are not seen. A beam meeting its surface at an incidence (angle between
/// the beam and the surface normal) beyond profile.grazing_dropout_angle returns nothing (+inf,
/// REP-117), as a phase-shift or time-of-flight scanner loses the weak echo of a grazing surface;
/// a hit nearer than range_min reads -inf. Noise as in SimulateScan(SegmentWorld).
LaserScan SimulateScan(const SimWorld& world, const Pose2D& sensor_pose, const LaserProfile& profile,
                       double laser_height, double stamp, std::mt19937_64* rng);

}  // namespace sar_slam::core
