// map_publisher_node's two halves that need no master: turning a map_server file into the
// messages it latches, and its parameters.
#include "sar_slam/core/grid/map_io.h"
#include "sar_slam/ros/map_publisher.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace sar_slam::ros_bridge {
namespace {

namespace fs = std::filesystem;

class MapMessagesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("sar_slam_map_publisher_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // A 3 x 2 map, 0.05 m cells, origin (-1.5, 2.0, 0):
  //   row 1 (upper):  unknown  occupied  free
  //   row 0 (lower):  free     free      occupied
  std::string SaveSmallMap() const {
    core::MapData map;
    map.resolution = 0.05;
    map.origin = Eigen::Vector3d(-1.5, 2.0, 0.0);
    map.width = 3;
    map.height = 2;
    map.cells = {core::kMapFree, core::kMapFree, core::kMapOccupied,
                 core::kMapUnknown, core::kMapOccupied, core::kMapFree};
    core::SaveMap(map, (dir_ / "small").string());
    return (dir_ / "small.yaml").string();
  }

  std::string WriteFile(const std::string& name, const std::string& text) const {
    const fs::path path = dir_ / name;
    std::ofstream(path) << text;
    return path.string();
  }

  fs::path dir_;
};

TEST_F(MapMessagesTest, CarriesTheCellsRowMajorFromTheOrigin) {
  const MapMessages messages = LoadMapMessages(SaveSmallMap(), "map", 12.5);
  const nav_msgs::OccupancyGrid& grid = messages.map;
  EXPECT_EQ(grid.header.frame_id, "map");
  EXPECT_EQ(grid.header.stamp, ros::Time(12, 500000000));
  EXPECT_EQ(grid.info.map_load_time, ros::Time(12, 500000000));
  EXPECT_EQ(grid.info.width, 3u);
  EXPECT_EQ(grid.info.height, 2u);
  EXPECT_FLOAT_EQ(grid.info.resolution, 0.05f);
  EXPECT_DOUBLE_EQ(grid.info.origin.position.x, -1.5);
  EXPECT_DOUBLE_EQ(grid.info.origin.position.y, 2.0);
  EXPECT_DOUBLE_EQ(grid.info.origin.orientation.w, 1.0);
  const std::vector<std::int8_t> expected = {0, 0, 100, -1, 100, 0};
  EXPECT_EQ(grid.data, expected);
}

TEST_F(MapMessagesTest, MetadataIsTheGridsInfo) {
  const MapMessages messages = LoadMapMessages(SaveSmallMap(), "world", 3.0);
  EXPECT_EQ(messages.map.header.frame_id, "world");
  EXPECT_EQ(messages.metadata, messages.map.info);
}

TEST_F(MapMessagesTest, MissingYamlIsRefusedNamingTheFile) {
  const std::string missing = (dir_ / "no_such_map.yaml").string();
  try {
    LoadMapMessages(missing, "map", 0.0);
    FAIL() << "a missing yaml was accepted";
  } catch (const core::MapIoError& error) {
    EXPECT_NE(std::string(error.what()).find(missing), std::string::npos) << error.what();
  }
}

TEST_F(MapMessagesTest, MissingImageIsRefusedNamingTheImage) {
  const std::string yaml = WriteFile("lost_image.yaml",
                                     "image: lost.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\n"
                                     "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  try {
    LoadMapMessages(yaml, "map", 0.0);
    FAIL() << "a yaml whose image is missing was accepted";
  } catch (const core::MapIoError& error) {
    EXPECT_NE(std::string(error.what()).find("lost.pgm"), std::string::npos) << error.what();
  }
}

TEST_F(MapMessagesTest, MalformedYamlIsRefusedNamingTheField) {
  SaveSmallMap();  // small.pgm exists: only the resolution is wrong
  const std::string yaml = WriteFile("bad_resolution.yaml",
                                     "image: small.pgm\nresolution: -0.05\norigin: [0.0, 0.0, 0.0]\n"
                                     "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  try {
    LoadMapMessages(yaml, "map", 0.0);
    FAIL() << "a negative resolution was accepted";
  } catch (const core::MapIoError& error) {
    EXPECT_NE(std::string(error.what()).find("resolution"), std::string::npos) << error.what();
  }
}

TEST(MapPublisherOptions, YamlIsRequiredAndFrameDefaultsToMap) {
  core::ParamMap params;
  const auto missing = core::LoadOptions<MapPublisherOptions>(params);
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().find("'yaml'"), std::string::npos) << missing.error();

  params.Set("yaml", std::string("/maps/floor.yaml"));
  const auto loaded = core::LoadOptions<MapPublisherOptions>(params);
  ASSERT_TRUE(loaded.ok()) << loaded.error();
  EXPECT_EQ(loaded.value().yaml, "/maps/floor.yaml");
  EXPECT_EQ(loaded.value().frame_id, "map");
}

TEST(MapPublisherOptions, EmptyNamesAndUnknownKeysAreRefused) {
  core::ParamMap params;
  params.Set("yaml", std::string(""));
  params.Set("frame_id", std::string(""));
  params.Set("frme_id", std::string("map"));
  const auto loaded = core::LoadOptions<MapPublisherOptions>(params);
  ASSERT_FALSE(loaded.ok());
  const std::string error = loaded.error();
  EXPECT_NE(error.find("yaml is not empty"), std::string::npos) << error;
  EXPECT_NE(error.find("frame_id is not empty"), std::string::npos) << error;
  EXPECT_NE(error.find("'frme_id'"), std::string::npos) << error;
}

}  // namespace
}  // namespace sar_slam::ros_bridge
