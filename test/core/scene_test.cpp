#include "sar_slam/core/grid/map_io.h"
#include "sar_slam/core/sim/scene.h"
#include "sar_slam/core/sim/stereo_render.h"

#include "../support/datasets.h"

#include <gtest/gtest.h>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>

namespace sar_slam::core {
namespace {

namespace fs = std::filesystem;

class SceneFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("sar_slam_scene_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    // A 10 x 8 m room of 0.1 m cells with a border wall.
    MapData map;
    map.resolution = 0.1;
    map.width = 100;
    map.height = 80;
    map.cells.assign(100 * 80, kMapFree);
    for (int c = 0; c < 100; ++c) map.at(c, 0) = map.at(c, 79) = kMapOccupied;
    for (int r = 0; r < 80; ++r) map.at(0, r) = map.at(99, r) = kMapOccupied;
    SaveMap(map, (dir_ / "room").string());
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Write(const std::string& text) {
    const std::string path = (dir_ / "scene.yaml").string();
    std::ofstream(path) << text;
    return path;
  }

  static std::string Valid() {
    return "map: room.yaml\nwall_height: 2.5\nseed: 4\n"
           "textures: {walls: bricks, floor: tiles, ceiling: plaster}\n"
           "start: [2.0, 2.0, 0.5]\n"
           "debris:\n  - {name: d, min: [5.0, 1.0], max: [9.0, 6.0], damage: heavily_damaged}\n"
           "objects:\n  - {name: v, class: victim, colour: [200, 30, 40], shape: cylinder, size: [0.4, 0.4, 0.3], "
           "pose: [3.0, 6.0, 0.0]}\n";
  }

  fs::path dir_;
};

TEST_F(SceneFiles, ValidSceneLoadsAndBuilds) {
  const Result<SceneSpec> scene = LoadScene(Write(Valid()));
  ASSERT_TRUE(scene.ok()) << scene.error();
  const SceneSpec& s = scene.value();
  EXPECT_EQ(s.name, "scene");
  EXPECT_EQ(s.map.width, 100);
  EXPECT_DOUBLE_EQ(s.start.theta, 0.5);
  ASSERT_EQ(s.debris.size(), 1u);
  EXPECT_EQ(s.debris[0].damage, DamageLevel::kHeavilyDamaged);
  ASSERT_EQ(s.objects.size(), 1u);
  EXPECT_EQ(s.objects[0].shape, ObjectShape::kCylinder);
  EXPECT_EQ(s.objects[0].colour[0], 200);
  // 4 x 5 m at 0.3 pieces per m² = 6 pieces, each inside the region, none near the start.
  const std::vector<DebrisPiece> pieces = PlaceDebris(s);
  EXPECT_EQ(pieces.size(), 6u);
  for (const DebrisPiece& p : pieces) {
    EXPECT_GE(p.pose.x, 5.0);
    EXPECT_LE(p.pose.x, 9.0);
    EXPECT_GE(std::min(p.size_x, p.size_y), 0.3);
    EXPECT_LE(std::max(p.size_x, p.size_y), 0.8);
  }
  const SimWorld world = BuildWorld(s);
  EXPECT_EQ(world.faces().size(), 8u + 4u * pieces.size());  // border ring + debris boxes
  ASSERT_EQ(world.cylinders().size(), 1u);
  EXPECT_EQ(world.cylinders()[0].object, 0);
  // The victim is seen 3 m north of the start... minus its radius, below the wall ahead of it.
  EXPECT_NEAR(world.CastAtHeight({3.0, 2.0}, M_PI / 2.0, 10.0, 0.1)->range, 3.8, 1e-12);
  // Higher damage levels place more and larger debris.
  for (int level = 1; level < 5; ++level) {
    EXPECT_GT(DensityOf(static_cast<DamageLevel>(level)).pieces_per_m2,
              DensityOf(static_cast<DamageLevel>(level - 1)).pieces_per_m2);
    EXPECT_GT(DensityOf(static_cast<DamageLevel>(level)).max_size,
              DensityOf(static_cast<DamageLevel>(level - 1)).max_size);
  }
}

TEST_F(SceneFiles, BadScenesAreRefusedNamingTheField) {
  const auto error = [&](const std::string& from, const std::string& to) {
    std::string text = Valid();
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    return LoadScene(Write(text)).error();
  };
  const std::string file = (dir_ / "scene.yaml").string() + ": ";
  EXPECT_EQ(error("floor: tiles, ", ""), file + "textures/floor: missing");
  EXPECT_EQ(error("walls: bricks", "walls: marble"),
            file + "textures/walls: unknown texture 'marble' (known: bricks, posters, plaster, tiles, rubble)");
  EXPECT_EQ(error("pose: [3.0, 6.0, 0.0]", "pose: [12.0, 6.0, 0.0]"),
            file + "objects[0].pose: (12, 6) is outside the map ((0, 0) to (10, 8))");
  EXPECT_EQ(error("size: [0.4, 0.4, 0.3]", "size: [0.4, -0.4, 0.3]"),
            file + "objects[0].size: every dimension must be positive (m)");
  EXPECT_EQ(error("damage: heavily_damaged", "damage: ruined"),
            file + "debris[0].damage: unknown level 'ruined' (known: basically_intact, minor_destruction, "
                   "moderately_destroyed, heavily_damaged, completely_collapsed)");
  EXPECT_EQ(error("max: [9.0, 6.0]", "max: [11.0, 6.0]"),
            file + "debris[0]: region (5, 1) to (11, 6) reaches outside the map ((0, 0) to (10, 8))");
  EXPECT_EQ(error("start: [2.0, 2.0, 0.5]", "start: [0.05, 2.0, 0.5]"),
            file + "start: (0.05, 2) is not on a free cell of the map");
  EXPECT_EQ(error("wall_height: 2.5", "wall_height: -1"), file + "wall_height: must be in (0, 20] m");
  EXPECT_EQ(error("class: victim", "klass: victim"),
            file + "objects[0].klass: unknown field\n" + file + "objects[0].class: missing");
  EXPECT_EQ(error("map: room.yaml", "map: nowhere.yaml").rfind(file + "map: ", 0), 0u);
  // Several problems are reported together.
  EXPECT_EQ(LoadScene(Write("map: room.yaml\n")).status().problems().size(), 3u);  // wall_height, textures, start
  EXPECT_EQ(LoadScene((dir_ / "absent.yaml").string()).error(), (dir_ / "absent.yaml").string() + ": cannot read the scene file");
}

TEST_F(SceneFiles, Routes) {
  const std::string path = (dir_ / "route.yaml").string();
  std::ofstream(path) << "waypoints: [[1, 2], [3.5, 4]]\n";
  const auto route = LoadRoute(path);
  ASSERT_TRUE(route.ok()) << route.error();
  ASSERT_EQ(route.value().size(), 2u);
  EXPECT_DOUBLE_EQ(route.value()[1].x(), 3.5);
  std::ofstream(path) << "waypoints: [[1, 2], [3.5]]\n";
  EXPECT_EQ(LoadRoute(path).error(), path + ": waypoints[1]: must be [x, y] with finite numbers");
}

// Every shipped scene loads, its route stays in free space, and its rendered views are rich enough
// for SIFT (Lowe 2004): a median of at least 300 keypoints per frame along the route.
TEST(ShippedScenes, LoadAndGiveSiftFeatures) {
  // Every scene in config/scenes/, and at least the three the project promises.
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(test::SourcePath("config/scenes"))) {
    if (entry.is_regular_file() && entry.path().extension() == ".yaml") names.push_back(entry.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"collapsed_building", "large_hall", "office_loop"}));
  StereoCameraOptions camera;
  auto sift = cv::SIFT::create();
  for (const std::string& name : names) {
    const Result<SceneSpec> scene = LoadScene(test::SourcePath("config/scenes/" + name + ".yaml"));
    ASSERT_TRUE(scene.ok()) << scene.error();
    const auto route = LoadRoute(test::SourcePath("config/scenes/routes/" + name + ".yaml"));
    ASSERT_TRUE(route.ok()) << route.error();
    const SimWorld world = BuildWorld(scene.value());
    std::vector<int> counts;
    Eigen::Vector2d from = scene.value().start.translation();
    for (const Eigen::Vector2d& to : route.value()) {
      // The left camera 0.5 m along the leg, looking along it.
      const Eigen::Vector2d d = (to - from).normalized();
      const Eigen::Vector2d at = from + 0.5 * d;
      // The whole leg keeps a Pioneer's footprint (0.3 m) clear of anything it cannot drive over.
      for (double t = 0.0; t <= (to - from).norm(); t += 0.1) {
        const Eigen::Vector2d p = from + t * d;
        ASSERT_GT(world.Clearance(p, 0.02), 0.35) << name << ": route leg from " << from.transpose() << " at "
                                                  << p.transpose();
      }
      const cv::Mat image = RenderView(world, Pose2D(at.x(), at.y(), std::atan2(d.y(), d.x())), camera, nullptr);
      cv::Mat grey;
      cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
      std::vector<cv::KeyPoint> keypoints;
      sift->detect(grey, keypoints);
      counts.push_back(static_cast<int>(keypoints.size()));
      from = to;
    }
    std::sort(counts.begin(), counts.end());
    const int median = counts[counts.size() / 2];
    std::printf("%s: SIFT keypoints per frame min %d median %d max %d over %zu frames\n", name.c_str(), counts.front(),
                median, counts.back(), counts.size());
    EXPECT_GE(median, 300) << name;
  }
}

}  // namespace
}  // namespace sar_slam::core
