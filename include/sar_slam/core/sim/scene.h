// A simulator scene: the walls from a map_server map, plus a scene yaml that says how tall they
// are, how they look, where the building is damaged (debris placed from the damage level), where
// the objects of interest stand and where the robot starts.
//
//   map: office_loop_map.yaml      # map_server yaml, relative to the scene file
//   wall_height: 2.5               # m, also the ceiling
//   seed: 7                        # debris placement and texture patterns (optional, default 1)
//   textures: {walls: posters, floor: tiles, ceiling: plaster}   # see TextureKinds()
//   start: [2.0, 2.5, 0.0]         # x, y, yaw in the map frame
//   debris:                        # optional
//     - {name: east_wing, min: [20, 2], max: [28, 8], damage: heavily_damaged}
//   objects:                       # optional
//     - {name: victim_1, class: victim, colour: [200, 30, 30], shape: cylinder,
//        size: [0.4, 0.4, 0.3], pose: [12.0, 3.0, 0.0]}
//
// Every problem is reported with the field it is in ("objects[1].size: ..."), all at once.
#pragma once

#include "sar_slam/core/common/status.h"
#include "sar_slam/core/geometry/pose2d.h"
#include "sar_slam/core/grid/map_data.h"
#include "sar_slam/core/sim/sim_world.h"

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace sar_slam::core {

/// The five damage levels of a disaster site, from intact to collapsed.
enum class DamageLevel { kBasicallyIntact, kMinorDestruction, kModeratelyDestroyed, kHeavilyDamaged, kCompletelyCollapsed };

/// "basically_intact", "minor_destruction", "moderately_destroyed", "heavily_damaged",
/// "completely_collapsed".
const std::vector<std::string>& DamageLevelNames();
std::string ToString(DamageLevel level);

/// How much debris a damage level places: pieces per square metre of the region, and the range of
/// their footprint edge (m). Heights are drawn between 0.5 and 1.2 times the edge.
struct DebrisDensity {
  double pieces_per_m2 = 0.0;
  double min_size = 0.0;
  double max_size = 0.0;
};
DebrisDensity DensityOf(DamageLevel level);

struct DebrisRegion {
  std::string name;
  Eigen::Vector2d min = Eigen::Vector2d::Zero();
  Eigen::Vector2d max = Eigen::Vector2d::Zero();
  DamageLevel damage = DamageLevel::kBasicallyIntact;
};

enum class ObjectShape { kBox, kCylinder };

struct ObjectOfInterest {
  std::string name;
  std::string object_class;  ///< "victim", "hazard" or "marker"
  std::array<int, 3> colour{{255, 0, 0}};  ///< R, G, B in 0..255
  ObjectShape shape = ObjectShape::kBox;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  ///< x, y, height (m); a cylinder's diameter is x
  Pose2D pose;
};

struct SceneSpec {
  std::string name;      ///< the scene file's name without folder and extension
  std::string map_yaml;  ///< absolute or relative to the working directory, as resolved
  MapData map;
  double wall_height = 2.5;
  std::uint64_t seed = 1;
  std::string wall_texture, floor_texture, ceiling_texture;
  Pose2D start;
  std::vector<DebrisRegion> debris;
  std::vector<ObjectOfInterest> objects;
};

/// Reads and validates a scene yaml and the map it names.
/// @return the scene, or every problem found, each naming its file and field: missing or unknown
///         fields, a missing or unknown texture, a missing map file, sizes that are not positive,
///         regions or objects outside the map, a start pose outside the map or in a wall.
Result<SceneSpec> LoadScene(const std::string& path);

/// A route for the simulated robot: waypoints (x, y) in the map frame, driven in order.
///   waypoints: [[13.5, 4.75], [27.0, 4.75]]
/// @return the waypoints, or an error naming the file and field (missing, not pairs of numbers,
///         empty, unknown fields).
Result<std::vector<Eigen::Vector2d>> LoadRoute(const std::string& path);

/// A piece of debris as placed in the world.
struct DebrisPiece {
  Pose2D pose;
  double size_x = 0.0, size_y = 0.0, height = 0.0;
};

/// Places the debris of every region (seeded by scene.seed): a region gets round(area * density)
/// pieces, none within 1 m of the start pose.
std::vector<DebrisPiece> PlaceDebris(const SceneSpec& scene);

/// The world of a scene: walls from the map, debris, objects (index i of scene.objects is
/// Face::object / Cylinder::object i), textures made from scene.seed.
SimWorld BuildWorld(const SceneSpec& scene);

}  // namespace sar_slam::core
