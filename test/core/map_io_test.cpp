#include "sar_slam/core/grid/map_io.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace sar_slam::core {
namespace {

namespace fs = std::filesystem;

class MapIoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("sar_slam_map_io_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  static std::string Read(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }
  void Write(const std::string& name, const std::string& text) const {
    std::ofstream(Path(name), std::ios::binary) << text;
  }
  fs::path dir_;
};

// 3 x 2 cells: bottom row (row 0) free, occupied, unknown; top row 19, 20, 65.
MapData SmallMap() {
  MapData map;
  map.resolution = 0.05;
  map.origin = Eigen::Vector3d(-1.5, 2.25, 0.0);
  map.width = 3;
  map.height = 2;
  map.cells = {kMapFree, kMapOccupied, kMapUnknown, 19, 20, 65};
  return map;
}

TEST_F(MapIoTest, TrinaryPixelsAndYamlText) {
  SaveMap(SmallMap(), Path("m"));
  const std::string pgm = Read(Path("m.pgm"));
  const std::string header = "P5\n# CREATOR: sar_slam 0.050 m/pix\n3 2\n255\n";
  ASSERT_EQ(pgm.substr(0, header.size()), header);
  // Image rows run top-down: first the map's top row (19 -> free, 20 -> unknown, 65 -> occupied).
  const std::string pixels = pgm.substr(header.size());
  const std::string expected = {char(254), char(205), char(0), char(254), char(0), char(205)};
  EXPECT_EQ(pixels, expected);
  EXPECT_EQ(Read(Path("m.yaml")),
            "image: m.pgm\nmode: trinary\nresolution: 0.05\norigin: [-1.5, 2.25, 0]\nnegate: 0\n"
            "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
}

TEST_F(MapIoTest, TrinaryRoundTripIsExact) {
  MapData map = SmallMap();
  map.cells = {kMapFree, kMapOccupied, kMapUnknown, kMapUnknown, kMapFree, kMapOccupied};
  SaveMap(map, Path("a"));
  MapMetadata meta;
  const MapData loaded = LoadMap(Path("a.yaml"), &meta);
  EXPECT_EQ(loaded.cells, map.cells);
  EXPECT_EQ(loaded.width, 3);
  EXPECT_EQ(loaded.height, 2);
  EXPECT_DOUBLE_EQ(loaded.resolution, 0.05);
  EXPECT_EQ(loaded.origin, map.origin);
  EXPECT_EQ(meta.mode, MapMode::kTrinary);
  SaveMap(loaded, Path("b"));
  EXPECT_EQ(Read(Path("a.pgm")), Read(Path("b.pgm")));
}

TEST_F(MapIoTest, RawRoundTripKeepsEveryValue) {
  MapData map = SmallMap();
  map.cells = {0, 1, 50, 99, 100, kMapUnknown};
  MapSaveOptions raw;
  raw.mode = MapMode::kRaw;
  SaveMap(map, Path("r"), raw);
  EXPECT_EQ(LoadMap(Path("r.yaml")).cells, map.cells);
}

TEST_F(MapIoTest, MapServerThresholdsAndNegate) {
  // One row of pixels 0, 89, 90, 204, 205, 255 read by map_server's rules.
  const std::string pixels = {char(0), char(89), char(90), char(204), char(205), char(255)};
  Write("t.pgm", "P5\n6 1\n255\n" + pixels);
  Write("t.yaml", "image: t.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  // occupancy = (255 - v) / 255: 1.0, 0.651, 0.647, 0.2, 0.19608 (just above free_thresh: this is
  // why 205 is the unknown colour), 0.
  EXPECT_EQ(LoadMap(Path("t.yaml")).cells, (std::vector<std::int8_t>{100, 100, -1, -1, -1, 0}));
  Write("s.yaml", "image: t.pgm\nmode: scale\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  // scale: 1 + 98 * (p - free) / (occ - free) for the two in between.
  const auto scaled = LoadMap(Path("s.yaml")).cells;
  EXPECT_EQ(scaled[2], static_cast<std::int8_t>(1 + static_cast<int>(98.0 * ((165.0 / 255.0) - 0.196) / (0.65 - 0.196))));
  EXPECT_EQ(scaled[3], static_cast<std::int8_t>(1 + static_cast<int>(98.0 * ((51.0 / 255.0) - 0.196) / (0.65 - 0.196))));
  Write("n.yaml", "image: t.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 1\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  // negate: occupancy = v / 255: 0, 0.349, 0.353, 0.8, 0.804, 1.
  EXPECT_EQ(LoadMap(Path("n.yaml")).cells, (std::vector<std::int8_t>{0, -1, -1, 100, 100, 100}));
}

TEST_F(MapIoTest, BadFilesNameTheProblem) {
  Write("ok.pgm", "P5\n1 1\n255\n" + std::string(1, char(0)));
  auto expect_error = [&](const std::string& yaml, const std::string& fragment) {
    Write("bad.yaml", yaml);
    try {
      LoadMap(Path("bad.yaml"));
      ADD_FAILURE() << "no error for: " << yaml;
    } catch (const MapIoError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  expect_error("resolution: 0.1\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n",
               "missing field 'image'");
  expect_error("image: ok.pgm\nresolution: fast\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n",
               "field 'resolution' has the wrong type");
  expect_error("image: ok.pgm\nresolution: -1\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n",
               "field 'resolution' must be positive");
  expect_error("image: ok.pgm\nresolution: 1\norigin: [0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n",
               "field 'origin' must be [x, y, yaw]");
  expect_error("image: ok.pgm\nresolution: 1\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.1\nfree_thresh: 0.196\n",
               "free < occupied");
  expect_error("image: missing.pgm\nresolution: 1\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n",
               "cannot read the image");
  expect_error("image: ok.pgm\nmode: fancy\nresolution: 1\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n",
               "unknown map mode 'fancy'");
  expect_error("image: [unclosed\n", "not valid yaml");
  EXPECT_THROW(LoadMap(Path("nothing.yaml")), MapIoError);
}

TEST_F(MapIoTest, RefusesToSaveAnInconsistentMap) {
  MapData map = SmallMap();
  map.cells.pop_back();
  EXPECT_THROW(SaveMap(map, Path("x")), MapIoError);
  EXPECT_THROW(SaveMap(MapData{}, Path("y")), MapIoError);
}

}  // namespace
}  // namespace sar_slam::core
