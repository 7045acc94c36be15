// Test node of dpslam_bad_input.test: the dpslam node against everything a scan stream can get wrong.
//
// The robot stands at the centre of a 6 m x 6 m square room (odom -> base_link is the identity at
// every stamp, base_link -> base_laser static). Each scan is sent alone and the test waits until
// the node's diagnostics account for it (received, and processed, dropped or waiting for tf), so
// the counts are exact: no scan is dropped for being busy. The sequence: good scans, one with NaN
// and +-inf ranges (REP-117: processed, its beams counted by kind), one whose every range is NaN
// (a blinded laser: dropped), a changed beam count, an older and an equal stamp, an
// invalid header, an empty frame id, a stamp older than tf's cache, three scans in a frame tf has
// never heard of (the MessageFilter queue holds 2: one is pushed out, two wait), then good scans
// again. The node must stay up, count each drop under its reason, and still serve /map; save_map
// must write what /map holds; map -> odom and the diagnostics must go on while a service holds the
// filter; reset must start a new map; an odometry jump is dropped and taken up in map -> odom.
#include "sar_slam/core/grid/map_io.h"
#include "sar_slam/ros/msg_conversion.h"
#include "sar_slam/SaveFile.h"

#include "../support/dpslam_harness.h"

#include <nav_msgs/GetMap.h>
#include <std_srvs/Trigger.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace sar_slam::ros_bridge {
namespace {

namespace fs = std::filesystem;
using test::Harness;
using test::kBeams;

Harness* harness = nullptr;

SaveFile::Response CallWithPath(const std::string& service, const std::string& path) {
  SaveFile srv;
  srv.request.path = path;
  EXPECT_TRUE(ros::service::call(service, srv));
  return srv.response;
}

SaveFile::Response SaveMap(const std::string& path) { return CallWithPath("/dpslam/save_map", path); }

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

TEST(DpSlamBadInput, NothingIsPublishedBeforeTheFirstScan) {
  Harness& h = *harness;
  ASSERT_TRUE(h.WaitFor([&] { return h.diagnostics_received > 0; })) << "no diagnostics from the dpslam node";
  ASSERT_TRUE(h.WaitFor([&] { return h.scan_pub.getNumSubscribers() > 0 && h.tf_pub.getNumSubscribers() > 1; }));
  EXPECT_EQ(h.Count("scans received"), 0u);
  // The tf timer runs from start-up at 20 Hz: a 0.5 s window would hold ten broadcasts.
  h.WaitFor([] { return false; }, 0.5);
  EXPECT_TRUE(h.map_to_odom_stamps.empty()) << "map -> odom published before any scan";
  EXPECT_FALSE(h.map.has_value()) << "/map published before any scan";
  const SaveFile::Response saved = SaveMap("/tmp/never_written");
  EXPECT_FALSE(saved.success);
  EXPECT_NE(saved.message.find("no scan processed yet"), std::string::npos) << saved.message;
  // dynamic_map is there, and fails until there is a map (as slam_gmapping's does).
  ASSERT_TRUE(ros::service::waitForService("/dynamic_map", ros::Duration(10.0)));
  nav_msgs::GetMap none;
  EXPECT_FALSE(ros::service::call("/dynamic_map", none));
}

TEST(DpSlamBadInput, EveryBadScanIsDroppedAndCountedUnderItsReason) {
  Harness& h = *harness;
  h.t0 = ros::Time::now();
  test::PublishStandingRobot(h);

  for (int i = 0; i < 4; ++i) h.Send(h.Scan(h.Stamp(0.1 * i)));
  ASSERT_TRUE(h.WaitFor([&] { return h.Count("scans processed") == 4; }));
  ASSERT_TRUE(h.WaitFor([&] { return !h.map_to_odom_stamps.empty(); })) << "no map -> odom after a scan";

  sensor_msgs::LaserScan rep117 = h.Scan(h.Stamp(0.4));
  rep117.ranges[0] = std::numeric_limits<float>::quiet_NaN();
  rep117.ranges[1] = std::numeric_limits<float>::infinity();
  rep117.ranges[2] = -std::numeric_limits<float>::infinity();
  h.Send(rep117);
  EXPECT_EQ(h.Count("scans processed"), 5u);
  sensor_msgs::LaserScan blind = h.Scan(h.Stamp(0.45));
  std::fill(blind.ranges.begin(), blind.ranges.end(), std::numeric_limits<float>::quiet_NaN());
  h.Send(blind);

  h.Send(h.Scan(h.Stamp(0.5), kBeams - 1));  // changed beam count
  h.Send(h.Scan(h.Stamp(0.3)));              // older than the last one used
  h.Send(h.Scan(h.Stamp(0.4)));              // equal to it
  sensor_msgs::LaserScan invalid = h.Scan(h.Stamp(0.6));
  invalid.range_max = 0.0f;
  h.Send(invalid);
  h.Send(h.Scan(h.Stamp(0.6), kBeams, ""));         // no frame
  h.Send(h.Scan(h.Stamp(-100.0)));                   // older than tf's 60 s cache
  for (int i = 0; i < 3; ++i) h.Send(h.Scan(h.Stamp(0.7 + 0.1 * i), kBeams, "ghost_laser"));  // no tf ever
  for (int i = 0; i < 2; ++i) h.Send(h.Scan(h.Stamp(1.0 + 0.1 * i)));

  EXPECT_EQ(h.Count("scans received"), 17u);
  EXPECT_EQ(h.Count("scans processed"), 7u);
  EXPECT_EQ(h.Count("scans waiting for tf"), 2u);
  EXPECT_EQ(h.Count("scans dropped"), 8u);
  EXPECT_EQ(h.Count("dropped: no_usable_beams"), 1u);
  EXPECT_EQ(h.Count("dropped: beam_count_changed"), 1u);
  EXPECT_EQ(h.Count("dropped: stamp_not_increasing"), 2u);
  EXPECT_EQ(h.Count("dropped: invalid_scan_header"), 1u);
  EXPECT_EQ(h.Count("dropped: tf_empty_frame_id"), 1u);
  EXPECT_EQ(h.Count("dropped: tf_too_old"), 1u);
  EXPECT_EQ(h.Count("dropped: tf_not_available"), 1u);
  EXPECT_EQ(h.Count("dropped: busy"), 0u);
  EXPECT_EQ(h.Count("particles"), 5u);
  // The beams of the 7 processed scans by kind: the REP-117 scan's three, the rest hits.
  EXPECT_EQ(h.Count("beams: hits"), 7 * kBeams - 3);
  EXPECT_EQ(h.Count("beams: no return (+inf or beyond range_max)"), 1u);
  EXPECT_EQ(h.Count("beams: too close (-inf or below range_min)"), 1u);
  EXPECT_EQ(h.Count("beams: invalid (NaN), ignored"), 1u);

  // Still up, still mapping: the latest /map shows the room's walls and its free inside.
  ASSERT_TRUE(h.WaitFor([&] { return h.map.has_value() && h.Count("map updates") == 7; }));
  const std::size_t occupied = std::count(h.map->data.begin(), h.map->data.end(), 100);
  const std::size_t free = std::count(h.map->data.begin(), h.map->data.end(), 0);
  std::cout << "/map: " << h.map->info.width << " x " << h.map->info.height << " cells, " << occupied
            << " occupied, " << free << " free\n";
  EXPECT_EQ(h.map->header.frame_id, "map");
  EXPECT_FLOAT_EQ(h.map->info.resolution, 0.05f);
  // The beams end on 12 m of wall (the front wall and the front halves of the side walls), 240
  // cells of 5 cm, and cross the 6 m x 3 m in front of the laser, 7200 cells.
  EXPECT_GT(occupied, 150u);
  EXPECT_GT(free, 2000u);
}

TEST(DpSlamBadInput, SaveMapWritesWhatMapServes) {
  Harness& h = *harness;
  ASSERT_TRUE(h.map.has_value());
  const fs::path dir = fs::temp_directory_path() / ("sar_slam_dpslam_save_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string prefix = (dir / "room").string();
  const SaveFile::Response saved = SaveMap(prefix);
  ASSERT_TRUE(saved.success) << saved.message;
  const core::MapData loaded = core::LoadMap(prefix + ".yaml");
  const nav_msgs::OccupancyGrid& served = *h.map;
  ASSERT_EQ(loaded.width, static_cast<int>(served.info.width));
  ASSERT_EQ(loaded.height, static_cast<int>(served.info.height));
  EXPECT_NEAR(loaded.resolution, served.info.resolution, 1e-9);
  EXPECT_NEAR(loaded.origin.x(), served.info.origin.position.x, 1e-9);
  EXPECT_NEAR(loaded.origin.y(), served.info.origin.position.y, 1e-9);
  // Trinary: SaveMap writes >= 65 occupied, <= 19 free, the rest unknown (map_io.h).
  std::size_t differing = 0;
  for (std::size_t i = 0; i < served.data.size(); ++i) {
    const int v = served.data[i];
    const int expected = v < 0 ? -1 : v >= 65 ? 100 : v <= 19 ? 0 : -1;
    if (loaded.cells[i] != expected) ++differing;
  }
  EXPECT_EQ(differing, 0u);
  // dynamic_map (slam_gmapping's service) serves the same map.
  nav_msgs::GetMap dynamic;
  ASSERT_TRUE(ros::service::call("/dynamic_map", dynamic));
  EXPECT_EQ(dynamic.response.map.header.frame_id, "map");
  EXPECT_EQ(dynamic.response.map.data, served.data);
  EXPECT_EQ(dynamic.response.map.info.width, served.info.width);
  const SaveFile::Response unwritable = SaveMap("/proc/no_such_dir/map");
  EXPECT_FALSE(unwritable.success);
  EXPECT_NE(unwritable.message.find("cannot save the map"), std::string::npos) << unwritable.message;
  fs::remove_all(dir);
}

// A service holds the filter for as long as its file takes (a large state: seconds). It runs on its
// own thread, so map -> odom and the diagnostics go on meanwhile. Here save_state writes into a FIFO
// that the test reads only afterwards; the state is larger than the pipe's 64 KiB buffer (checked
// below), so the call cannot finish before that. With the services on the spinner this test saw 1
// transform and 0 reports in 20 s.
TEST(DpSlamBadInput, MapToOdomAndDiagnosticsGoOnWhileAServiceHoldsTheFilter) {
  Harness& h = *harness;
  const fs::path fifo = fs::temp_directory_path() / ("sar_slam_dpslam_fifo_" + std::to_string(::getpid()));
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0) << "mkfifo " << fifo;
  SaveFile::Response saved;
  std::thread caller([&] { saved = CallWithPath("/dpslam/save_state", fifo.string()); });
  // The node opens the FIFO for writing inside the service, with the filter held; this open
  // returns once it has.
  const int reader = ::open(fifo.c_str(), O_RDONLY);
  ASSERT_GE(reader, 0);
  const std::size_t stamps = h.map_to_odom_stamps.size(), reports = h.diagnostics_received;
  // 20 Hz and 20 Hz (diagnostic_period 0.05): 10 of each take half a second.
  EXPECT_TRUE(h.WaitFor([&] {
    return h.map_to_odom_stamps.size() >= stamps + 10 && h.diagnostics_received >= reports + 10;
  })) << "map -> odom and diagnostics stopped while save_state held the filter: "
      << h.map_to_odom_stamps.size() - stamps << " transforms, " << h.diagnostics_received - reports << " reports";
  std::string state;
  char buffer[65536];
  for (ssize_t n; (n = ::read(reader, buffer, sizeof buffer)) > 0;) state.append(buffer, static_cast<std::size_t>(n));
  ::close(reader);
  caller.join();
  EXPECT_TRUE(saved.success) << saved.message;
  EXPECT_GT(state.size(), 65536u) << "the state fits the pipe's buffer: the call could finish unread";
  fs::remove(fifo);
}

// save_state writes the whole filter; load_state of a bad file refuses and keeps the running map;
// loading the saved file restores it exactly (saving again gives the same bytes).
TEST(DpSlamBadInput, SaveStateAndLoadStateRoundTripAndBadFilesAreRefused) {
  const fs::path dir = fs::temp_directory_path() / ("sar_slam_dpslam_state_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string first = (dir / "first.state").string(), second = (dir / "second.state").string();
  const SaveFile::Response saved = CallWithPath("/dpslam/save_state", first);
  ASSERT_TRUE(saved.success) << saved.message;
  EXPECT_EQ(saved.message, "wrote the state after 7 scans to " + first);
  EXPECT_FALSE(fs::exists(first + ".partial")) << "the file written beside the target was left behind";
  { std::ofstream(dir / "garbage.state") << "not a state file"; }
  const SaveFile::Response garbage = CallWithPath("/dpslam/load_state", (dir / "garbage.state").string());
  EXPECT_FALSE(garbage.success);
  EXPECT_NE(garbage.message.find("the running map is unchanged"), std::string::npos) << garbage.message;
  const SaveFile::Response missing = CallWithPath("/dpslam/load_state", (dir / "missing.state").string());
  EXPECT_FALSE(missing.success);
  EXPECT_NE(missing.message.find("cannot open it for reading"), std::string::npos) << missing.message;
  const SaveFile::Response loaded = CallWithPath("/dpslam/load_state", first);
  ASSERT_TRUE(loaded.success) << loaded.message;
  ASSERT_TRUE(CallWithPath("/dpslam/save_state", second).success);
  const std::string a = ReadBytes(first), b = ReadBytes(second);
  EXPECT_GT(a.size(), 1000u);
  EXPECT_TRUE(a == b) << "the state saved after loading differs from the one loaded";
  EXPECT_FALSE(CallWithPath("/dpslam/save_state", "/proc/no_such_dir/x.state").success);
  const SaveFile::Response unnamed = CallWithPath("/dpslam/save_state", "");
  EXPECT_FALSE(unnamed.success);
  EXPECT_NE(unnamed.message.find("path is empty"), std::string::npos) << unnamed.message;
  fs::remove_all(dir);
}

TEST(DpSlamBadInput, ResetStartsANewMapFromTheSameSeed) {
  Harness& h = *harness;
  std_srvs::Trigger reset;
  ASSERT_TRUE(ros::service::call("/dpslam/reset", reset));
  EXPECT_TRUE(reset.response.success) << reset.response.message;
  EXPECT_FALSE(SaveMap("/tmp/never_written").success);  // the new filter has no scan yet
  // The stamp check starts over too: a scan older than the last one before the reset is used.
  h.Send(h.Scan(h.Stamp(0.05)));
  EXPECT_EQ(h.Count("scans processed"), 8u);
  EXPECT_EQ(h.Count("scans dropped"), 8u);
}

// A restarted base driver: odom -> base_link jumps 1 km between two scans (from 21.5 s on). The
// scan there is dropped as odometry_jump, the next one is processed, and map -> odom takes the jump
// up, so base_link stays where the robot stood in the map instead of flying off with the odometry.
TEST(DpSlamBadInput, AnOdometryJumpIsDroppedAndMapToOdomTakesItUp) {
  Harness& h = *harness;
  tf2_msgs::TFMessage odometry;
  for (int i = 0; i <= 40; ++i) {
    geometry_msgs::TransformStamped t = test::Identity(h.Stamp(21.0 + 0.05 * i), "odom", "base_link");
    if (i > 10) t.transform.translation.x = 1000.0;
    odometry.transforms.push_back(t);
  }
  h.tf_pub.publish(odometry);
  h.Send(h.Scan(h.Stamp(21.2)));
  h.Send(h.Scan(h.Stamp(21.8)));  // the odometry 1 km on: a jump
  h.Send(h.Scan(h.Stamp(22.3)));  // still there: the odometry goes on from the last scan's pose
  EXPECT_EQ(h.Count("scans processed"), 10u);
  EXPECT_EQ(h.Count("dropped: odometry_jump"), 1u);
  ASSERT_TRUE(h.WaitFor([&] { return h.map_to_odom && h.map_to_odom->translation.x < -900.0; }))
      << "map -> odom did not take the jump up";
  EXPECT_NEAR(h.map_to_odom->translation.x, -1000.0, 0.1);
  EXPECT_NEAR(h.map_to_odom->translation.y, 0.0, 0.1);
}

}  // namespace
}  // namespace sar_slam::ros_bridge

int main(int argc, char** argv) {
  ros::init(argc, argv, "dpslam_bad_input_test");
  ::testing::InitGoogleTest(&argc, argv);
  sar_slam::test::Harness harness;
  sar_slam::ros_bridge::harness = &harness;
  return RUN_ALL_TESTS();
}
