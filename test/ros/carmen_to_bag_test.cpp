// The carmen_to_bag and dataset_to_bag executables end to end: usage and file errors, a malformed
// log, and every shared log, with the bag read back by rosbag. The expected odometry of each scan
// is parsed here from the log's own FLASER fields, independently of the core reader.
#include "sar_slam/ros/msg_conversion.h"

#include "../support/datasets.h"

#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2_msgs/TFMessage.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

namespace sar_slam::ros_bridge {
namespace {

namespace fs = std::filesystem;

struct ToolRun {
  int status = -1;
  std::string output;  // stdout and stderr
};

// The tools are built beside this test binary (devel/lib/sar_slam).
std::string Tool(const std::string& name) { return (fs::read_symlink("/proc/self/exe").parent_path() / name).string(); }

std::string Quote(const std::string& text) { return "'" + text + "'"; }

ToolRun Execute(const std::string& command) {
  ToolRun run;
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return run;
  char buffer[4096];
  std::size_t read = 0;
  while ((read = std::fread(buffer, 1, sizeof(buffer), pipe)) > 0) run.output.append(buffer, read);
  const int status = ::pclose(pipe);
  run.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

fs::path TempDir() {
  const fs::path dir = fs::temp_directory_path() / ("sar_slam_carmen_to_bag_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

// stamp -> (x, y, theta) of the FLASER odom fields, parsed with plain stream extraction.
std::multimap<double, std::array<double, 3>> FlaserOdometry(const std::string& path) {
  std::multimap<double, std::array<double, 3>> odometry;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string type;
    std::size_t n = 0;
    if (!(fields >> type) || type != "FLASER" || !(fields >> n)) continue;
    std::vector<double> values(n + 7);
    for (double& value : values) fields >> value;
    odometry.emplace(values[n + 6], std::array<double, 3>{values[n + 3], values[n + 4], values[n + 5]});
  }
  return odometry;
}

TEST(CarmenToBagTool, UsageAndFileErrors) {
  ASSERT_TRUE(fs::exists(Tool("carmen_to_bag"))) << "build the carmen_to_bag target";
  EXPECT_EQ(Execute(Tool("carmen_to_bag")).status, 2);
  EXPECT_EQ(Execute(Tool("carmen_to_bag") + " a.log").status, 2);
  EXPECT_EQ(Execute(Tool("carmen_to_bag") + " a.log b.bag --max-range").status, 2);
  EXPECT_EQ(Execute(Tool("carmen_to_bag") + " a.log b.bag --max-range abc").status, 2);
  EXPECT_EQ(Execute(Tool("carmen_to_bag") + " a.log b.bag --bogus").status, 2);
  const ToolRun missing = Execute(Tool("carmen_to_bag") + " /nonexistent/a.log " + Quote((TempDir() / "a.bag").string()));
  EXPECT_EQ(missing.status, 1);
  EXPECT_NE(missing.output.find("cannot open '/nonexistent/a.log'"), std::string::npos) << missing.output;
  EXPECT_EQ(Execute(Tool("carmen_to_bag") + " --help").status, 0);
  EXPECT_EQ(Execute(Tool("dataset_to_bag") + " --format gmapping a b").status, 2);
  EXPECT_EQ(Execute(Tool("dataset_to_bag") + " --format tinyslam a b --rate 5").status, 2);
  EXPECT_EQ(Execute(Tool("dataset_to_bag") + " --format dpslam /nonexistent b.bag").status, 1);
  EXPECT_EQ(Execute(Tool("bag_validate")).status, 2);
  EXPECT_EQ(Execute(Tool("bag_validate") + " /nonexistent.bag").status, 1);
}

TEST(CarmenToBagTool, MalformedLinesAreReportedAndSkipped) {
  const std::string bag = (TempDir() / "malformed.bag").string();
  const ToolRun run = Execute(Tool("carmen_to_bag") + " " + Quote(test::SourcePath("test/data/carmen_malformed.log")) +
                          " " + Quote(bag));
  ASSERT_EQ(run.status, 0) << run.output;
  for (const char* expected :
       {"lines read         10 (1 comments, 0 blank)", "records            FLASER 2, PARAM 1",
        "unused types       NEFF 1",
        "malformed lines    5 (2 truncated, 1 wrong beam count, 1 NaN or inf, 1 text in a number field)",
        "line 4: FLASER is truncated: it ends after the host name, the logger timestamp is missing",
        "line 5: FLASER declares 4 beams but carries 3 readings",
        "line 6: FLASER reading 2 (field 4) 'nan' is not finite",
        "line 7: FLASER reading 3 (field 5) 'x' is not a number", "scans written      2",
        "base_link -> base_laser: x = 0.1 m (PARAM robot_frontlaser_offset)"}) {
    EXPECT_NE(run.output.find(expected), std::string::npos) << "missing '" << expected << "' in\n" << run.output;
  }
  EXPECT_NE(run.output.find("line 10: FLASER is truncated: 4 fields"), std::string::npos) << run.output;
  const ToolRun validate = Execute(Tool("bag_validate") + " " + Quote(bag));
  EXPECT_EQ(validate.status, 0) << validate.output;
}

struct SharedLog {
  const char* file;
  std::size_t scans_written;
  std::size_t scans_skipped;
};

class CarmenToBagShared : public ::testing::TestWithParam<SharedLog> {};

TEST_P(CarmenToBagShared, EveryWrittenScanHasItsLogOdometryInTfAtItsStamp) {
  const SharedLog& shared = GetParam();
  SAR_SLAM_REQUIRE_DATASET(log, std::string("laser2d/radish/") + shared.file);
  ros::Time::init();
  const std::string bag_path = (TempDir() / (std::string(shared.file) + ".bag")).string();
  const ToolRun run = Execute(Tool("carmen_to_bag") + " " + Quote(log) + " " + Quote(bag_path));
  ASSERT_EQ(run.status, 0) << run.output;
  EXPECT_NE(run.output.find("scans written      " + std::to_string(shared.scans_written) + "\n"), std::string::npos)
      << run.output;
  if (shared.scans_skipped > 0) {
    EXPECT_NE(run.output.find("skipped scans      " + std::to_string(shared.scans_skipped) + " (" +
                              std::to_string(shared.scans_skipped) + " stamp goes backwards)"),
              std::string::npos)
        << run.output;
  }

  const std::multimap<double, std::array<double, 3>> expected = FlaserOdometry(log);
  rosbag::Bag bag(bag_path, rosbag::bagmode::Read);
  std::vector<double> scan_stamps;
  std::map<ros::Time, core::Pose2D> tf;
  std::size_t odometry = 0;
  for (const rosbag::MessageInstance& message : rosbag::View(bag)) {
    if (message.getTopic() == "/scan") {
      const auto scan = message.instantiate<sensor_msgs::LaserScan>();
      scan_stamps.push_back(FromRosTime(scan->header.stamp));
      ASSERT_EQ(scan->header.frame_id, "base_laser");
    } else if (message.getTopic() == "/tf") {
      const auto tf_message = message.instantiate<tf2_msgs::TFMessage>();  // keeps the message alive
      for (const auto& transform : tf_message->transforms) {
        ASSERT_EQ(transform.header.frame_id, "odom");
        ASSERT_EQ(transform.child_frame_id, "base_link");
        tf[transform.header.stamp] = *FromRosTransform(transform.transform);
      }
    } else if (message.getTopic() == "/odom") {
      ++odometry;
    }
  }
  ASSERT_EQ(scan_stamps.size(), shared.scans_written);
  EXPECT_EQ(odometry, shared.scans_written);
  EXPECT_EQ(tf.size(), shared.scans_written);
  for (std::size_t i = 0; i < scan_stamps.size(); ++i) {
    if (i > 0) {
      ASSERT_GT(scan_stamps[i], scan_stamps[i - 1]);
    }
    const auto at = tf.find(ToRosTime(scan_stamps[i]));
    ASSERT_NE(at, tf.end()) << "no odom -> base_link at scan stamp " << scan_stamps[i];
    ASSERT_EQ(expected.count(scan_stamps[i]), 1u) << scan_stamps[i];
    const std::array<double, 3>& pose = expected.find(scan_stamps[i])->second;
    ASSERT_NEAR(at->second.x, pose[0], 1e-9) << scan_stamps[i];
    ASSERT_NEAR(at->second.y, pose[1], 1e-9) << scan_stamps[i];
    ASSERT_NEAR(core::AngleDiff(at->second.theta, pose[2]), 0.0, 1e-9) << scan_stamps[i];
  }
  const ToolRun validate = Execute(Tool("bag_validate") + " " + Quote(bag_path));
  EXPECT_EQ(validate.status, 0) << validate.output;
  EXPECT_NE(validate.output.find("0 errors"), std::string::npos) << validate.output;
}

INSTANTIATE_TEST_SUITE_P(SharedLogs, CarmenToBagShared,
                         ::testing::Values(SharedLog{"intel-noisy-odom.log", 906, 4},
                                           SharedLog{"intel-corrected.log", 906, 4},
                                           SharedLog{"aces-noisy-odom.log", 440, 0},
                                           SharedLog{"aces-corrected.log", 440, 0},
                                           SharedLog{"malaga-campus-loop-raw.log", 225, 0}),
                         [](const ::testing::TestParamInfo<SharedLog>& info) {
                           std::string name = info.param.file;
                           name = name.substr(0, name.find('.'));
                           for (char& c : name) c = c == '-' ? '_' : c;
                           return name;
                         });

struct OtherLog {
  const char* format;
  const char* file;
  std::size_t scans;
};

class DatasetToBagShared : public ::testing::TestWithParam<OtherLog> {};

TEST_P(DatasetToBagShared, WritesEveryScanWithOdometry) {
  const OtherLog& other = GetParam();
  SAR_SLAM_REQUIRE_DATASET(log, other.file);
  const std::string bag_path = (TempDir() / (fs::path(other.file).filename().string() + ".bag")).string();
  const ToolRun run = Execute(Tool("dataset_to_bag") + " --format " + other.format + " " + Quote(log) + " " + Quote(bag_path));
  ASSERT_EQ(run.status, 0) << run.output;
  EXPECT_NE(run.output.find("scans written      " + std::to_string(other.scans) + "\n"), std::string::npos)
      << run.output;
  rosbag::Bag bag(bag_path, rosbag::bagmode::Read);
  std::map<std::string, std::size_t> counts;
  for (const rosbag::MessageInstance& message : rosbag::View(bag)) ++counts[message.getTopic()];
  EXPECT_EQ(counts, (std::map<std::string, std::size_t>{
                        {"/odom", other.scans}, {"/scan", other.scans}, {"/tf", other.scans}, {"/tf_static", 1}}));
  EXPECT_EQ(Execute(Tool("bag_validate") + " " + Quote(bag_path)).status, 0);
}

INSTANTIATE_TEST_SUITE_P(SharedLogs, DatasetToBagShared,
                         ::testing::Values(OtherLog{"dpslam", "laser2d/dpslam/loop5.log", 551},
                                           OtherLog{"tinyslam", "laser2d/tinyslam/exp1.dat", 756},
                                           OtherLog{"tinyslam", "laser2d/tinyslam/exp3.dat", 525}),
                         [](const ::testing::TestParamInfo<OtherLog>& info) {
                           return fs::path(info.param.file).stem().string();
                         });

}  // namespace
}  // namespace sar_slam::ros_bridge
