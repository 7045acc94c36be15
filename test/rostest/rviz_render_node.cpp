// rviz renders the map during a replay: the test builds a building floor plan and a bag of a
// Pioneer driving down its corridor, starts a virtual X server, runs
//   roslaunch sar_slam replay.launch bag:=... map_yaml:=... robot:=pioneer3dx rviz:=true
// on it (rviz with config/sar_slam.rviz on Mesa's software renderer) and takes screenshots until
// the 3-D panel shows the map, or a deadline passes. It also checks that map_publisher_node serves
// the floor plan cell for cell (on /map and static_map) and refuses a map it cannot read.
//
// The 3-D panel is found as the bounding box of the rows and columns rich in the configured
// background colour (Qt's widgets never use it over a whole row); a map pixel is one of the
// colours rviz's "map" palette gives a trinary map, blended with the background at the display's
// alpha (rviz map_display.cpp, makeMapPalette: free 0 -> white, occupied 100 -> black, unknown -1
// -> (0x70, 0x89, 0x86)).
#include "sar_slam/core/grid/map_io.h"
#include "sar_slam/ros/msg_conversion.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <nav_msgs/GetMap.h>
#include <nav_msgs/OccupancyGrid.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <poll.h>
#include <ros/ros.h>
#include <rosbag/bag.h>
#include <rosgraph_msgs/Clock.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <tf2_msgs/TFMessage.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace sar_slam::test {
namespace {

namespace fs = std::filesystem;
namespace bridge = ros_bridge;

// ---- fixtures: a floor plan and a drive through it ---------------------------------------------

constexpr double kResolution = 0.05;
constexpr double kLaserAhead = 0.1095;  // base_link -> base_laser of urdf/pioneer3dx.urdf
constexpr double kScanPeriod = 0.1;
constexpr double kSpeed = 0.2;           // m/s along the corridor
constexpr double kDriveSeconds = 120.0;  // as long as the screenshot deadline: rviz comes up mid-replay
constexpr double kBagStart = 1000.0;     // bag stamps, seconds
constexpr double kMaxRange = 30.0;
// The 3-D panel takes most of the 1280 x 960 screen; a smaller one means rviz is still laying out
// its window (or the layout in the config broke).
constexpr int kMinPanelArea = 1280 * 960 / 3;

// A 28 x 18 m building in a 30 x 20 m map: a corridor along x with four rooms on either side, two
// of them behind closed doors and unexplored (unknown inside), rubble in two others.
core::MapData MakeFloorPlan() {
  core::MapData map;
  map.resolution = kResolution;
  map.origin = Eigen::Vector3d(-15.0, -10.0, 0.0);
  map.width = 600;
  map.height = 400;
  map.cells.assign(static_cast<std::size_t>(map.width) * map.height, core::kMapUnknown);
  const auto fill = [&map](double x0, double y0, double x1, double y1, std::int8_t value) {
    const int c0 = static_cast<int>(std::lround((x0 - map.origin.x()) / kResolution));
    const int c1 = static_cast<int>(std::lround((x1 - map.origin.x()) / kResolution));
    const int r0 = static_cast<int>(std::lround((y0 - map.origin.y()) / kResolution));
    const int r1 = static_cast<int>(std::lround((y1 - map.origin.y()) / kResolution));
    for (int r = r0; r < r1; ++r) {
      for (int c = c0; c < c1; ++c) map.at(c, r) = value;
    }
  };
  const auto wall = [&fill](double x0, double y0, double x1, double y1) {
    fill(x0, y0, x1, y1, core::kMapOccupied);
  };
  fill(-14.0, -9.0, 14.0, 9.0, core::kMapFree);
  fill(7.0, 1.0, 14.0, 9.0, core::kMapUnknown);     // north-east room, door closed
  fill(-14.0, -9.0, -7.0, -1.0, core::kMapUnknown);  // south-west room, door closed
  wall(-14.2, -9.2, 14.2, -9.0);
  wall(-14.2, 9.0, 14.2, 9.2);
  wall(-14.2, -9.2, -14.0, 9.2);
  wall(14.0, -9.2, 14.2, 9.2);
  for (const double side : {-1.0, 1.0}) {
    const double y0 = side > 0 ? 1.0 : -1.2;
    wall(-14.0, y0, 14.0, y0 + 0.2);  // corridor wall
    for (const double x : {-7.0, 0.0, 7.0}) {
      wall(x - 0.1, side > 0 ? 1.0 : -9.0, x + 0.1, side > 0 ? 9.0 : -1.0);  // room partitions
    }
  }
  for (const double door : {-10.5, -3.5, 3.5}) fill(door - 0.5, 1.0, door + 0.5, 1.2, core::kMapFree);
  for (const double door : {-3.5, 3.5, 10.5}) fill(door - 0.5, -1.2, door + 0.5, -1.0, core::kMapFree);
  wall(-12.0, 5.0, -11.0, 5.6);  // rubble
  wall(9.0, -6.0, 10.2, -5.0);
  return map;
}

// Range from (x, y) along `angle` to the first occupied cell, marching a quarter cell at a time;
// +inf (REP-117: no return) when nothing is hit within kMaxRange.
float CastRay(const core::MapData& map, double x, double y, double angle) {
  const double step = kResolution / 4.0;
  const int steps = static_cast<int>(kMaxRange / step);
  for (int k = 1; k <= steps; ++k) {
    const double range = k * step;
    const int c = static_cast<int>(std::floor((x + range * std::cos(angle) - map.origin.x()) / kResolution));
    const int r = static_cast<int>(std::floor((y + range * std::sin(angle) - map.origin.y()) / kResolution));
    if (c < 0 || r < 0 || c >= map.width || r >= map.height) break;
    if (map.at(c, r) == core::kMapOccupied) return static_cast<float>(range);
  }
  return std::numeric_limits<float>::infinity();
}

// The Pioneer drives from (-12, 0) along the corridor at kSpeed, logging a 181-beam scan, its
// odometry and odom -> base_link every kScanPeriod, and the path so far on /trajectory each
// second. The odometry is exact and its frame coincides with the map's: map -> odom is identity.
void WriteReplayBag(const core::MapData& map, const std::string& path) {
  rosbag::Bag bag(path, rosbag::bagmode::Write);
  core::Trajectory2D trajectory;
  const int steps = static_cast<int>(std::lround(kDriveSeconds / kScanPeriod));
  for (int i = 0; i <= steps; ++i) {
    const double stamp = kBagStart + i * kScanPeriod;
    const ros::Time time = bridge::ToRosTime(stamp);
    const core::Pose2D base(-12.0 + kSpeed * i * kScanPeriod, 0.0, 0.0);

    core::LaserScan scan;
    scan.stamp = stamp;
    scan.frame_id = "base_laser";
    scan.angle_min = static_cast<float>(-M_PI / 2.0);
    scan.angle_increment = static_cast<float>(M_PI / 180.0);
    scan.scan_time = static_cast<float>(kScanPeriod);
    scan.range_min = 0.1f;
    scan.range_max = static_cast<float>(kMaxRange);
    const Eigen::Vector2d laser = base * Eigen::Vector2d(kLaserAhead, 0.0);
    for (int beam = 0; beam < 181; ++beam) {
      scan.ranges.push_back(CastRay(map, laser.x(), laser.y(), base.theta + scan.BeamAngle(beam)));
    }
    bag.write("/scan", time, bridge::ToRosScan(scan));

    bridge::Odometry2D odometry;
    odometry.stamp = stamp;
    odometry.frame_id = "odom";
    odometry.child_frame_id = "base_link";
    odometry.pose = base;
    odometry.twist = Eigen::Vector3d(kSpeed, 0.0, 0.0);
    bag.write("/odom", time, bridge::ToRosOdometry(odometry));

    tf2_msgs::TFMessage tf;
    tf.transforms.push_back(bridge::ToRosTransformStamped(base, stamp, "odom", "base_link"));
    bag.write("/tf", time, tf);

    trajectory.emplace_back(stamp, base);
    if (i % 10 == 0) bag.write("/trajectory", time, bridge::ToRosPath(trajectory, "map"));
  }
}

// ---- processes ---------------------------------------------------------------------------------

// A child process in its own process group, its output in a log file; stopped when destroyed.
// posix_spawn, not fork: this process runs roscpp's threads, and a forked child of a threaded
// process may only call async-signal-safe functions before exec.
class Child {
 public:
  /// Runs argv[0] (looked up on PATH) with `environment` ("NAME=value") added to this process's.
  /// Every descriptor not marked close-on-exec is inherited.
  Child(const std::vector<std::string>& argv, const std::vector<std::string>& environment,
        const std::string& log_path) {
    std::vector<std::string> env_strings(environment);
    const auto overridden = [&environment](const std::string& entry) {
      const std::string name = entry.substr(0, entry.find('=') + 1);
      for (const std::string& assignment : environment) {
        if (assignment.compare(0, name.size(), name) == 0) return true;
      }
      return false;
    };
    for (char** entry = environ; *entry != nullptr; ++entry) {
      if (!overridden(*entry)) env_strings.emplace_back(*entry);
    }
    std::vector<char*> args, env;
    for (const std::string& arg : argv) args.push_back(const_cast<char*>(arg.c_str()));
    for (const std::string& entry : env_strings) env.push_back(const_cast<char*>(entry.c_str()));
    args.push_back(nullptr);
    env.push_back(nullptr);

    const int log = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    posix_spawn_file_actions_t actions;
    posix_spawnattr_t attributes;
    posix_spawn_file_actions_init(&actions);
    posix_spawnattr_init(&attributes);
    if (log >= 0) {
      posix_spawn_file_actions_adddup2(&actions, log, STDOUT_FILENO);
      posix_spawn_file_actions_adddup2(&actions, log, STDERR_FILENO);
    }
    posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP);
    posix_spawnattr_setpgroup(&attributes, 0);
    if (posix_spawnp(&pid_, args[0], &actions, &attributes, args.data(), env.data()) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&actions);
    posix_spawnattr_destroy(&attributes);
    if (log >= 0) ::close(log);
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  ~Child() { Stop(SIGINT, 30.0); }

  bool started() const { return pid_ > 0; }

  /// The exit status once the child has ended within `seconds`, else nullopt (it keeps running).
  std::optional<int> Wait(double seconds) {
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(seconds);
    while (pid_ > 0) {
      int status = 0;
      const pid_t done = ::waitpid(pid_, &status, WNOHANG);
      if (done == pid_) {
        pid_ = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      }
      if (ros::WallTime::now() > deadline) return std::nullopt;
      ros::WallDuration(0.05).sleep();
    }
    return std::nullopt;
  }

  /// Sends `signal`, gives the child `grace` seconds to end (roslaunch needs them to stop its
  /// nodes), then kills its process group.
  void Stop(int signal, double grace) {
    if (pid_ <= 0) return;
    ::kill(pid_, signal);
    if (Wait(grace)) return;
    ::kill(-pid_, SIGKILL);
    Wait(5.0);
  }

 private:
  pid_t pid_ = -1;
};

// A virtual X server on the first free display; Xvfb writes the number to -displayfd once it
// accepts connections, so no sleep is needed.
struct VirtualDisplay {
  std::unique_ptr<Child> server;
  std::string name;  // ":N"
};

VirtualDisplay StartVirtualDisplay(const std::string& log_path) {
  int pipe_fds[2];
  VirtualDisplay display;
  if (::pipe(pipe_fds) != 0) return display;
  ::fcntl(pipe_fds[0], F_SETFD, FD_CLOEXEC);  // only the write end goes to Xvfb
  display.server = std::make_unique<Child>(
      std::vector<std::string>{"Xvfb", "-displayfd", std::to_string(pipe_fds[1]), "-screen", "0",
                               "1280x960x24", "-nolisten", "tcp"},
      std::vector<std::string>{}, log_path);
  ::close(pipe_fds[1]);  // so that later children do not inherit it, and EOF comes if Xvfb dies
  std::string number;
  pollfd ready{pipe_fds[0], POLLIN, 0};
  while (::poll(&ready, 1, 30000) > 0) {
    char c = 0;
    if (::read(pipe_fds[0], &c, 1) != 1 || c == '\n') break;
    number += c;
  }
  ::close(pipe_fds[0]);
  if (!number.empty()) display.name = ":" + number;
  return display;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// ---- what the screenshot shows -------------------------------------------------------------------

struct RvizColours {
  cv::Vec3b background;          // BGR
  std::vector<cv::Vec3b> cells;  // free, occupied, unknown as rendered, BGR
  cv::Vec3b scan;                // the LaserScan display's flat colour, BGR
};

cv::Vec3b ParseColour(const std::string& text) {  // rviz writes "R; G; B"
  int r = 0, g = 0, b = 0;
  char sep = 0;
  std::istringstream(text) >> r >> sep >> g >> sep >> b;
  return cv::Vec3b(static_cast<uchar>(b), static_cast<uchar>(g), static_cast<uchar>(r));
}

// The colours the config makes rviz draw: its background, the palette of the Map display on /map
// blended over that background at the display's alpha, and the LaserScan display's colour.
RvizColours ReadColours(const std::string& rviz_config) {
  const YAML::Node config = YAML::LoadFile(rviz_config);
  const YAML::Node manager = config["Visualization Manager"];
  RvizColours colours;
  colours.background = ParseColour(manager["Global Options"]["Background Color"].as<std::string>());
  double alpha = 0.7;  // rviz's default for a Map display
  for (const YAML::Node& display : manager["Displays"]) {
    const std::string type = display["Class"].as<std::string>();
    if (type == "rviz/Map" && display["Topic"].as<std::string>() == "/map") {
      alpha = display["Alpha"].as<double>();
    }
    if (type == "rviz/LaserScan" && display["Topic"].as<std::string>() == "/scan") {
      colours.scan = ParseColour(display["Color"].as<std::string>());
    }
  }
  const cv::Vec3b free_white(255, 255, 255), occupied_black(0, 0, 0), unknown(0x86, 0x89, 0x70);
  for (const cv::Vec3b& palette : {free_white, occupied_black, unknown}) {
    cv::Vec3b blended;
    for (int i = 0; i < 3; ++i) {
      const double value = alpha * palette[i] + (1.0 - alpha) * colours.background[i];
      blended[i] = static_cast<uchar>(std::lround(value));
    }
    colours.cells.push_back(blended);
  }
  return colours;
}

bool Near(const cv::Vec3b& a, const cv::Vec3b& b, int tolerance) {
  for (int i = 0; i < 3; ++i) {
    if (std::abs(int(a[i]) - int(b[i])) > tolerance) return false;
  }
  return true;
}

struct Coverage {
  cv::Rect panel;          // the 3-D render panel
  long map_pixels = 0;     // pixels of the panel in a map colour
  double fraction = 0.0;   // map_pixels / panel area
  long scan_pixels = 0;    // pixels of the panel in the LaserScan display's colour
};

Coverage Measure(const cv::Mat& shot, const RvizColours& colours) {
  constexpr int kTolerance = 3;         // rounding of the blend in the software rasterizer
  constexpr int kMinBackgroundRun = 40;  // background pixels that mark a row or column of the panel
  std::vector<int> row_count(shot.rows, 0), col_count(shot.cols, 0);
  for (int r = 0; r < shot.rows; ++r) {
    for (int c = 0; c < shot.cols; ++c) {
      if (Near(shot.at<cv::Vec3b>(r, c), colours.background, 0)) {
        ++row_count[r];
        ++col_count[c];
      }
    }
  }
  const auto first_last = [](const std::vector<int>& count) {
    int first = -1, last = -1;
    for (int i = 0; i < static_cast<int>(count.size()); ++i) {
      if (count[i] < kMinBackgroundRun) continue;
      if (first < 0) first = i;
      last = i;
    }
    return std::make_pair(first, last);
  };
  const auto [top, bottom] = first_last(row_count);
  const auto [left, right] = first_last(col_count);
  Coverage coverage;
  if (top < 0 || left < 0) return coverage;
  coverage.panel = cv::Rect(left, top, right - left + 1, bottom - top + 1);
  for (int r = top; r <= bottom; ++r) {
    for (int c = left; c <= right; ++c) {
      const cv::Vec3b& pixel = shot.at<cv::Vec3b>(r, c);
      if (Near(pixel, colours.scan, kTolerance)) ++coverage.scan_pixels;
      for (const cv::Vec3b& cell : colours.cells) {
        if (Near(pixel, cell, kTolerance)) {
          ++coverage.map_pixels;
          break;
        }
      }
    }
  }
  coverage.fraction = static_cast<double>(coverage.map_pixels) / coverage.panel.area();
  return coverage;
}

// ---- the tests -----------------------------------------------------------------------------------

// A scratch directory for one test, removed with everything in it when the test ends, passed or
// not (a failing test prints the logs it needs).
class WorkDirectory {
 public:
  explicit WorkDirectory(const std::string& name)
      : path_(fs::temp_directory_path() / ("sar_slam_" + name + "_" + std::to_string(::getpid()))) {
    fs::create_directories(path_);
  }
  WorkDirectory(const WorkDirectory&) = delete;
  WorkDirectory& operator=(const WorkDirectory&) = delete;
  ~WorkDirectory() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  fs::path operator/(const std::string& file) const { return path_ / file; }

 private:
  fs::path path_;
};

fs::path ScreenshotPath() {
  const char* ros_home = std::getenv("ROS_HOME");
  const char* home = std::getenv("HOME");
  const fs::path dir = ros_home != nullptr && *ros_home != '\0' ? fs::path(ros_home)
                       : home != nullptr                        ? fs::path(home) / ".ros"
                                                                : fs::temp_directory_path();
  fs::create_directories(dir);
  return dir / "sar_slam_rviz_render.png";
}

fs::path SiblingExecutable(const std::string& name) {
  return fs::read_symlink("/proc/self/exe").parent_path() / name;
}

TEST(RvizRender, ShowsTheMapDuringAReplay) {
  const WorkDirectory dir("rviz_render");
  const core::MapData plan = MakeFloorPlan();
  core::SaveMap(plan, (dir / "floor").string());
  WriteReplayBag(plan, (dir / "replay.bag").string());

  // The stand-in for a SLAM node: the bag's odometry is exact, so map -> odom is the identity.
  tf2_ros::StaticTransformBroadcaster broadcaster;
  broadcaster.sendTransform(bridge::ToRosTransformStamped(core::Pose2D(), 0.0, "map", "odom"));

  ros::NodeHandle nh;
  std::optional<nav_msgs::OccupancyGrid> received;
  const ros::Subscriber map_subscriber = nh.subscribe<nav_msgs::OccupancyGrid>(
      "/map", 1, [&received](const nav_msgs::OccupancyGrid::ConstPtr& msg) { received = *msg; });
  std::optional<double> clock;  // the replay's time, from rosbag play's /clock
  const ros::Subscriber clock_subscriber = nh.subscribe<rosgraph_msgs::Clock>(
      "/clock", 10, [&clock](const rosgraph_msgs::Clock::ConstPtr& msg) { clock = msg->clock.toSec(); });

  const VirtualDisplay display = StartVirtualDisplay((dir / "xvfb.log").string());
  ASSERT_FALSE(display.name.empty()) << "Xvfb did not start: " << ReadFile((dir / "xvfb.log").string());
  Child launch({"roslaunch", "sar_slam", "replay.launch", "bag:=" + (dir / "replay.bag").string(),
                "map_yaml:=" + (dir / "floor.yaml").string(), "robot:=pioneer3dx", "rviz:=true"},
               {"DISPLAY=" + display.name, "LIBGL_ALWAYS_SOFTWARE=1"}, (dir / "roslaunch.log").string());
  ASSERT_TRUE(launch.started());

  // map_publisher_node serves the saved plan, cell for cell.
  const ros::WallTime map_deadline = ros::WallTime::now() + ros::WallDuration(60.0);
  while (!received && ros::ok() && ros::WallTime::now() < map_deadline) {
    ros::spinOnce();
    ros::WallDuration(0.05).sleep();
  }
  ASSERT_TRUE(received) << "no /map within 60 s:\n" << ReadFile((dir / "roslaunch.log").string());
  EXPECT_EQ(received->header.frame_id, "map");
  EXPECT_EQ(received->info.width, 600u);
  EXPECT_EQ(received->info.height, 400u);
  EXPECT_FLOAT_EQ(received->info.resolution, 0.05f);
  EXPECT_DOUBLE_EQ(received->info.origin.position.x, -15.0);
  EXPECT_DOUBLE_EQ(received->info.origin.position.y, -10.0);
  EXPECT_TRUE(received->data == plan.cells) << "the served map differs from the saved floor plan";
  nav_msgs::GetMap get_map;
  ASSERT_TRUE(ros::service::waitForService("static_map", ros::Duration(10.0)));
  ASSERT_TRUE(ros::service::call("static_map", get_map));
  EXPECT_EQ(get_map.response.map.info, received->info);
  EXPECT_TRUE(get_map.response.map.data == plan.cells) << "static_map differs from the saved floor plan";

  // Screenshots until the map covers 5 % of the 3-D panel (rviz on a software renderer takes
  // seconds to come up) in a shot taken after rosbag play's first /clock, or the deadline passes.
  // The map is latched and can be on screen before the replay starts: on a fast machine rviz is
  // up before rosbag play has advertised its topics (-d), so a shot counts only once /clock came.
  const RvizColours colours = ReadColours(std::string(SAR_SLAM_SOURCE_DIR) + "/config/sar_slam.rviz");
  const fs::path shot_path = ScreenshotPath();
  Coverage coverage;
  std::optional<double> clock_at_shot;
  int shots = 0;
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(kDriveSeconds);
  while (ros::ok() && ros::WallTime::now() < deadline) {
    ros::spinOnce();
    const std::optional<double> clock_before = clock;
    Child capture({"import", "-display", display.name, "-window", "root", shot_path.string()}, {},
                  (dir / "import.log").string());
    if (capture.Wait(30.0) == 0) {
      const cv::Mat shot = cv::imread(shot_path.string(), cv::IMREAD_COLOR);
      if (!shot.empty()) {
        ++shots;
        coverage = Measure(shot, colours);
        clock_at_shot = clock_before;
        if (clock_before && coverage.fraction >= 0.05 && coverage.panel.area() > kMinPanelArea) break;
      }
    }
    ros::WallDuration(1.0).sleep();
  }
  std::printf("rviz screenshot: %s (%d taken; 3-D panel %dx%d at (%d, %d); map on %.1f %%, scan on %ld "
              "pixels; replay at %.1f s)\n",
              shot_path.c_str(), shots, coverage.panel.width, coverage.panel.height, coverage.panel.x,
              coverage.panel.y, 100.0 * coverage.fraction, coverage.scan_pixels,
              clock_at_shot ? *clock_at_shot - kBagStart : -1.0);
  ::testing::Test::RecordProperty("screenshot", shot_path.string());
  ::testing::Test::RecordProperty("map_percent", std::to_string(100.0 * coverage.fraction));
  ::testing::Test::RecordProperty("scan_pixels", std::to_string(coverage.scan_pixels));
  EXPECT_GT(coverage.panel.area(), kMinPanelArea) << "3-D panel not found in " << shot_path;
  EXPECT_GE(coverage.fraction, 0.05) << "the map covers too little of the 3-D panel in " << shot_path
                                     << "\n" << ReadFile((dir / "roslaunch.log").string());
  // The shot was taken during the replay: rosbag was publishing the bag's clock.
  ASSERT_TRUE(clock_at_shot) << "no /clock from rosbag play before the screenshot";
  EXPECT_GE(*clock_at_shot, kBagStart);
  EXPECT_LT(*clock_at_shot, kBagStart + kDriveSeconds);

  launch.Stop(SIGINT, 30.0);
}

// Runs map_publisher_node with ~yaml set, under a name of its own; returns its exit status and log.
std::pair<std::optional<int>, std::string> RunMapPublisher(const std::string& name, const std::string& yaml) {
  const fs::path log =
      fs::temp_directory_path() / ("sar_slam_" + name + "_" + std::to_string(::getpid()) + ".log");
  Child node({SiblingExecutable("map_publisher_node").string(), "__name:=" + name, "_yaml:=" + yaml}, {},
             log.string());
  const std::optional<int> status = node.Wait(30.0);
  const std::string output = ReadFile(log.string());
  fs::remove(log);
  ros::param::del("/" + name);
  return {status, output};
}

TEST(MapPublisherNode, RefusesAMissingMap) {
  const auto [status, output] = RunMapPublisher("map_publisher_missing", "/nonexistent/floor.yaml");
  ASSERT_TRUE(status) << "map_publisher_node kept running without a map";
  EXPECT_EQ(*status, 1);
  EXPECT_NE(output.find("/nonexistent/floor.yaml: cannot open the map yaml"), std::string::npos) << output;
}

TEST(MapPublisherNode, RefusesAMalformedMap) {
  const WorkDirectory dir("map_publisher_malformed");
  std::ofstream(dir / "bad.yaml") << "image: bad.pgm\nresolution: 0.05\norigin: [0.0, 0.0]\nnegate: 0\n"
                                     "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
  const auto [status, output] = RunMapPublisher("map_publisher_malformed", (dir / "bad.yaml").string());
  ASSERT_TRUE(status) << "map_publisher_node kept running with a malformed map";
  EXPECT_EQ(*status, 1);
  EXPECT_NE(output.find("field 'origin' must be [x, y, yaw]"), std::string::npos) << output;
}

}  // namespace
}  // namespace sar_slam::test

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "rviz_render_test");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
