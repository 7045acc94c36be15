#include "sar_slam/core/sim/scene.h"

#include "sar_slam/core/grid/map_io.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

namespace sar_slam::core {
namespace {

std::string Folder(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? "." : path.substr(0, slash);
}

std::string Stem(const std::string& path) {
  const auto slash = path.find_last_of('/');
  std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  const auto dot = name.find_last_of('.');
  return dot == std::string::npos ? name : name.substr(0, dot);
}

// Reads fields of one yaml map, each problem prefixed with "file: field".
class FieldReader {
 public:
  FieldReader(std::string file, Status* status) : file_(std::move(file)), status_(status) {}

  void Problem(const std::string& field, const std::string& what) { status_->Add(file_ + ": " + field + ": " + what); }

  // Keys of `node` not in `known` are problems (a misspelt optional key must not be ignored).
  void RejectUnknown(const YAML::Node& node, const std::string& prefix, const std::set<std::string>& known) {
    if (!node.IsMap()) return;
    for (const auto& entry : node) {
      const std::string key = entry.first.as<std::string>();
      if (known.count(key) == 0) Problem(prefix + key, "unknown field");
    }
  }

  template <typename T>
  bool Get(const YAML::Node& node, const std::string& key, const std::string& field, T* out, bool required = true) {
    const YAML::Node value = node[key];
    if (!value) {
      if (required) Problem(field, "missing");
      return false;
    }
    try {
      *out = value.as<T>();
      return true;
    } catch (const YAML::Exception&) {
      Problem(field, "has the wrong type ('" + YAML::Dump(value) + "')");
      return false;
    }
  }

  // A list of exactly n numbers.
  bool Numbers(const YAML::Node& node, const std::string& key, const std::string& field, std::size_t n,
               std::vector<double>* out) {
    std::vector<double> values;
    if (!Get(node, key, field, &values)) return false;
    if (values.size() != n) {
      Problem(field, "needs " + std::to_string(n) + " numbers, has " + std::to_string(values.size()));
      return false;
    }
    for (double v : values) {
      if (!std::isfinite(v)) {
        Problem(field, "holds a value that is not finite");
        return false;
      }
    }
    *out = values;
    return true;
  }

 private:
  std::string file_;
  Status* status_;
};

// The map's extent in the map frame.
struct Bounds {
  double x0, y0, x1, y1;
  bool Contains(const Eigen::Vector2d& p) const { return p.x() >= x0 && p.x() <= x1 && p.y() >= y0 && p.y() <= y1; }
};

Bounds MapBounds(const MapData& map) {
  return {map.origin.x(), map.origin.y(), map.origin.x() + map.width * map.resolution,
          map.origin.y() + map.height * map.resolution};
}

std::string Point(const Eigen::Vector2d& p) {
  char text[64];
  std::snprintf(text, sizeof text, "(%g, %g)", p.x(), p.y());
  return text;
}

std::string BoundsText(const Bounds& b) { return Point({b.x0, b.y0}) + " to " + Point({b.x1, b.y1}); }

template <typename Enum>
bool ParseName(const std::string& text, const std::vector<std::string>& names, Enum* out) {
  const auto it = std::find(names.begin(), names.end(), text);
  if (it == names.end()) return false;
  *out = static_cast<Enum>(it - names.begin());
  return true;
}

std::string JoinNames(const std::vector<std::string>& names) {
  std::string text;
  for (const std::string& n : names) text += (text.empty() ? "" : ", ") + n;
  return text;
}

const std::vector<std::string> kObjectClasses = {"victim", "hazard", "marker"};
const std::vector<std::string> kShapes = {"box", "cylinder"};

}  // namespace

const std::vector<std::string>& DamageLevelNames() {
  static const std::vector<std::string> names = {"basically_intact", "minor_destruction", "moderately_destroyed",
                                                 "heavily_damaged", "completely_collapsed"};
  return names;
}

std::string ToString(DamageLevel level) { return DamageLevelNames()[static_cast<std::size_t>(level)]; }

DebrisDensity DensityOf(DamageLevel level) {
  // Each level roughly doubles the cover and grows the pieces, from scattered small items (a few
  // fallen objects) to a field of large blocks (a collapsed structure the robot cannot cross).
  switch (level) {
    case DamageLevel::kBasicallyIntact:
      return {0.02, 0.15, 0.3};
    case DamageLevel::kMinorDestruction:
      return {0.06, 0.2, 0.4};
    case DamageLevel::kModeratelyDestroyed:
      return {0.15, 0.25, 0.6};
    case DamageLevel::kHeavilyDamaged:
      return {0.3, 0.3, 0.8};
    case DamageLevel::kCompletelyCollapsed:
      return {0.6, 0.4, 1.1};
  }
  return {};
}

Result<SceneSpec> LoadScene(const std::string& path) {
  Status status;
  FieldReader r(path, &status);
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    return Status::Error(path + ": cannot read the scene file");
  } catch (const YAML::Exception& e) {
    return Status::Error(path + ": not valid YAML: " + e.what());
  }
  if (!root.IsMap()) return Status::Error(path + ": the scene must be a YAML map");
  r.RejectUnknown(root, "", {"map", "wall_height", "seed", "textures", "start", "debris", "objects"});

  SceneSpec scene;
  scene.name = Stem(path);
  std::string map_field;
  bool have_map = false;
  if (r.Get(root, "map", "map", &map_field)) {
    scene.map_yaml = map_field.empty() || map_field[0] == '/' ? map_field : Folder(path) + "/" + map_field;
    try {
      MapMetadata metadata;
      scene.map = LoadMap(scene.map_yaml, &metadata);
      have_map = true;
      if (metadata.origin.z() != 0.0) r.Problem("map", "the map's origin yaw must be 0 (walls are cast on the grid)");
    } catch (const MapIoError& e) {
      r.Problem("map", e.what());
    }
  }
  if (r.Get(root, "wall_height", "wall_height", &scene.wall_height) &&
      !(scene.wall_height > 0.0 && scene.wall_height <= 20.0)) {
    r.Problem("wall_height", "must be in (0, 20] m");
  }
  long long seed = 1;
  if (r.Get(root, "seed", "seed", &seed, false) && seed < 0) r.Problem("seed", "must be a non-negative integer");
  scene.seed = static_cast<std::uint64_t>(std::max(0LL, seed));

  const YAML::Node textures = root["textures"];
  if (!textures) {
    r.Problem("textures", "missing (needs walls, floor and ceiling)");
  } else {
    r.RejectUnknown(textures, "textures/", {"walls", "floor", "ceiling"});
    const std::pair<const char*, std::string*> slots[] = {
        {"walls", &scene.wall_texture}, {"floor", &scene.floor_texture}, {"ceiling", &scene.ceiling_texture}};
    for (const auto& [key, out] : slots) {
      const std::string field = std::string("textures/") + key;
      if (!r.Get(textures, key, field, out)) continue;
      const auto& kinds = TextureKinds();
      if (std::find(kinds.begin(), kinds.end(), *out) == kinds.end()) {
        r.Problem(field, "unknown texture '" + *out + "' (known: " + JoinNames(kinds) + ")");
      }
    }
  }

  const Bounds bounds = have_map ? MapBounds(scene.map) : Bounds{0, 0, 0, 0};
  std::vector<double> start;
  if (r.Numbers(root, "start", "start", 3, &start)) {
    scene.start = Pose2D(start[0], start[1], start[2]);
    if (have_map) {
      const Eigen::Vector2d p = scene.start.translation();
      const int c = static_cast<int>(std::floor((p.x() - bounds.x0) / scene.map.resolution));
      const int row = static_cast<int>(std::floor((p.y() - bounds.y0) / scene.map.resolution));
      if (!bounds.Contains(p) || c >= scene.map.width || row >= scene.map.height) {
        r.Problem("start", Point(p) + " is outside the map (" + BoundsText(bounds) + ")");
      } else if (scene.map.at(c, row) != kMapFree) {
        r.Problem("start", Point(p) + " is not on a free cell of the map");
      }
    }
  }

  const YAML::Node debris = root["debris"];
  if (debris && !debris.IsSequence()) r.Problem("debris", "must be a list");
  for (std::size_t i = 0; debris && debris.IsSequence() && i < debris.size(); ++i) {
    const std::string f = "debris[" + std::to_string(i) + "]";
    const YAML::Node d = debris[i];
    r.RejectUnknown(d, f + ".", {"name", "min", "max", "damage"});
    DebrisRegion region;
    r.Get(d, "name", f + ".name", &region.name);
    std::vector<double> lo, hi;
    const bool have_box = r.Numbers(d, "min", f + ".min", 2, &lo) & r.Numbers(d, "max", f + ".max", 2, &hi);
    if (have_box) {
      region.min = {lo[0], lo[1]};
      region.max = {hi[0], hi[1]};
      if (!(region.min.x() < region.max.x() && region.min.y() < region.max.y())) {
        r.Problem(f + ".max", "must be greater than min in x and y");
      } else if (have_map && (!bounds.Contains(region.min) || !bounds.Contains(region.max))) {
        r.Problem(f, "region " + Point(region.min) + " to " + Point(region.max) + " reaches outside the map (" +
                         BoundsText(bounds) + ")");
      }
    }
    std::string damage;
    if (r.Get(d, "damage", f + ".damage", &damage) && !ParseName(damage, DamageLevelNames(), &region.damage)) {
      r.Problem(f + ".damage", "unknown level '" + damage + "' (known: " + JoinNames(DamageLevelNames()) + ")");
    }
    scene.debris.push_back(region);
  }

  const YAML::Node objects = root["objects"];
  if (objects && !objects.IsSequence()) r.Problem("objects", "must be a list");
  for (std::size_t i = 0; objects && objects.IsSequence() && i < objects.size(); ++i) {
    const std::string f = "objects[" + std::to_string(i) + "]";
    const YAML::Node o = objects[i];
    r.RejectUnknown(o, f + ".", {"name", "class", "colour", "shape", "size", "pose"});
    ObjectOfInterest object;
    r.Get(o, "name", f + ".name", &object.name);
    if (r.Get(o, "class", f + ".class", &object.object_class) &&
        std::find(kObjectClasses.begin(), kObjectClasses.end(), object.object_class) == kObjectClasses.end()) {
      r.Problem(f + ".class", "unknown class '" + object.object_class + "' (known: " + JoinNames(kObjectClasses) + ")");
    }
    std::vector<double> colour;
    if (r.Numbers(o, "colour", f + ".colour", 3, &colour)) {
      for (int c = 0; c < 3; ++c) {
        if (colour[c] < 0.0 || colour[c] > 255.0 || colour[c] != std::floor(colour[c])) {
          r.Problem(f + ".colour", "each of R, G, B must be an integer in 0..255");
          break;
        }
        object.colour[static_cast<std::size_t>(c)] = static_cast<int>(colour[c]);
      }
    }
    std::string shape;
    if (r.Get(o, "shape", f + ".shape", &shape) && !ParseName(shape, kShapes, &object.shape)) {
      r.Problem(f + ".shape", "unknown shape '" + shape + "' (known: " + JoinNames(kShapes) + ")");
    }
    std::vector<double> size;
    if (r.Numbers(o, "size", f + ".size", 3, &size)) {
      object.size = {size[0], size[1], size[2]};
      if (!(object.size.minCoeff() > 0.0)) r.Problem(f + ".size", "every dimension must be positive (m)");
    }
    std::vector<double> pose;
    if (r.Numbers(o, "pose", f + ".pose", 3, &pose)) {
      object.pose = Pose2D(pose[0], pose[1], pose[2]);
      if (have_map && !bounds.Contains(object.pose.translation())) {
        r.Problem(f + ".pose", Point(object.pose.translation()) + " is outside the map (" + BoundsText(bounds) + ")");
      }
    }
    scene.objects.push_back(object);
  }
  if (!status.ok()) return status;
  return scene;
}

Result<std::vector<Eigen::Vector2d>> LoadRoute(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    return Status::Error(path + ": cannot read the route file");
  } catch (const YAML::Exception& e) {
    return Status::Error(path + ": not valid YAML: " + e.what());
  }
  Status status;
  FieldReader r(path, &status);
  if (!root.IsMap()) return Status::Error(path + ": the route must be a YAML map with 'waypoints'");
  r.RejectUnknown(root, "", {"waypoints"});
  std::vector<std::vector<double>> pairs;
  std::vector<Eigen::Vector2d> waypoints;
  if (r.Get(root, "waypoints", "waypoints", &pairs)) {
    if (pairs.empty()) r.Problem("waypoints", "is empty");
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      if (pairs[i].size() != 2 || !std::isfinite(pairs[i][0]) || !std::isfinite(pairs[i][1])) {
        r.Problem("waypoints[" + std::to_string(i) + "]", "must be [x, y] with finite numbers");
        continue;
      }
      waypoints.emplace_back(pairs[i][0], pairs[i][1]);
    }
  }
  if (!status.ok()) return status;
  return waypoints;
}

std::vector<DebrisPiece> PlaceDebris(const SceneSpec& scene) {
  std::mt19937_64 rng(scene.seed * 7919 + 17);
  std::vector<DebrisPiece> pieces;
  for (const DebrisRegion& region : scene.debris) {
    const DebrisDensity density = DensityOf(region.damage);
    const Eigen::Vector2d extent = region.max - region.min;
    const long count = std::lround(extent.x() * extent.y() * density.pieces_per_m2);
    std::uniform_real_distribution<double> ux(region.min.x(), region.max.x()), uy(region.min.y(), region.max.y());
    std::uniform_real_distribution<double> edge(density.min_size, density.max_size), yaw(-M_PI, M_PI),
        tall(0.5, 1.2);
    for (long i = 0; i < count; ++i) {
      DebrisPiece p;
      p.pose = Pose2D(ux(rng), uy(rng), yaw(rng));
      p.size_x = edge(rng);
      p.size_y = edge(rng);
      p.height = tall(rng) * std::max(p.size_x, p.size_y);
      // Drawn even when skipped, so a piece's place does not depend on the start pose.
      if ((p.pose.translation() - scene.start.translation()).norm() < 1.0) continue;
      pieces.push_back(p);
    }
  }
  return pieces;
}

SimWorld BuildWorld(const SceneSpec& scene) {
  SimWorld world;
  world.wall_height = scene.wall_height;
  // Distinct seeds per surface, so walls, floor and ceiling do not share a pattern.
  const int walls = world.AddTexturedMaterial(MakeTexture(scene.wall_texture, scene.seed * 4 + 1).value());
  world.floor_material = world.AddTexturedMaterial(MakeTexture(scene.floor_texture, scene.seed * 4 + 2).value());
  world.ceiling_material = world.AddTexturedMaterial(MakeTexture(scene.ceiling_texture, scene.seed * 4 + 3).value());
  world.AddWallsFromMap(scene.map, scene.wall_height, walls);
  if (!scene.debris.empty()) {
    const int rubble = world.AddTexturedMaterial(MakeTexture("rubble", scene.seed * 4 + 4).value());
    for (const DebrisPiece& p : PlaceDebris(scene)) {
      world.AddBox(p.pose.translation(), p.pose.theta, p.size_x, p.size_y, p.height, SurfaceKind::kDebris, rubble);
    }
  }
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const ObjectOfInterest& o = scene.objects[i];
    const int material = world.AddColourMaterial(
        cv::Vec3f(static_cast<float>(o.colour[2]), static_cast<float>(o.colour[1]), static_cast<float>(o.colour[0])));
    if (o.shape == ObjectShape::kBox) {
      world.AddBox(o.pose.translation(), o.pose.theta, o.size.x(), o.size.y(), o.size.z(), SurfaceKind::kObject,
                   material, static_cast<int>(i));
    } else {
      Cylinder c;
      c.centre = o.pose.translation();
      c.radius = o.size.x() / 2.0;
      c.height = o.size.z();
      c.material = material;
      c.object = static_cast<int>(i);
      world.AddCylinder(c);
    }
  }
  return world;
}

}  // namespace sar_slam::core
