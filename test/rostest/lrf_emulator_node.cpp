// Probe of lrf_emulator.test: lrf_driver_node against scip_emulator over a pty and over TCP.
// For each link it reads the emulator's truth log (every scan with its acquisition time, values
// and fault; unplug and replug times) and checks what the driver published:
//   - every scan the emulator sent intact arrives once, with the same ranges, the constant beam
//     count and the PP angles, stamped within 5 ms of its acquisition time, stamps increasing;
//   - scans with a checksum or truncation fault, and the one lost to the unplug, never arrive;
//   - the diagnostics count every fault, and scanning resumes within 2 s of the replug.
#include "sar_slam/core/drivers/scip_emulator.h"

#include <diagnostic_msgs/DiagnosticArray.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

namespace {

struct TruthScan {
  double acquisition = 0.0;
  std::string fault;
  std::vector<std::uint32_t> ranges_mm;
};

struct Truth {
  std::vector<TruthScan> scans;
  std::vector<double> unplugs;
  std::vector<double> replugs;
};

Truth ReadTruth(const std::string& path) {
  Truth truth;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    std::istringstream fields(line);
    std::string kind;
    std::getline(fields, kind, ',');
    if (kind == "unplug" || kind == "replug") {
      std::string time;
      std::getline(fields, time, ',');
      (kind == "unplug" ? truth.unplugs : truth.replugs).push_back(std::stod(time));
      continue;
    }
    if (kind != "scan") continue;
    std::string index, acquisition, stamp, fault, ranges;
    std::getline(fields, index, ',');
    std::getline(fields, acquisition, ',');
    std::getline(fields, stamp, ',');
    std::getline(fields, fault, ',');
    std::getline(fields, ranges);
    TruthScan scan;
    scan.acquisition = std::stod(acquisition);
    scan.fault = fault;
    std::istringstream values(ranges);
    for (std::uint32_t v; values >> v;) scan.ranges_mm.push_back(v);
    truth.scans.push_back(std::move(scan));
  }
  return truth;
}

struct Received {
  sensor_msgs::LaserScan scan;
  double arrival = 0.0;
};

// Everything one link's driver published; written by the spinner, read after it stops.
struct Link {
  std::mutex mutex;  ///< guards scans and diagnostics
  std::vector<Received> scans;
  std::map<std::string, std::string> diagnostics;  ///< the latest "SCIP laser" values
  double diagnostics_arrival = 0.0;                ///< when they arrived
  std::string truth_path;
};

void CheckLink(const std::string& name, Link* link) {
  SCOPED_TRACE(name);
  std::lock_guard<std::mutex> lock(link->mutex);
  const Truth truth = ReadTruth(link->truth_path);
  ASSERT_FALSE(link->scans.empty());
  ASSERT_EQ(truth.replugs.size(), 1u);

  // Geometry: the URG-04LX's PP (AMIN 44, AMAX 725, AFRT 384, ARES 1024), cluster 1.
  const double step = 2.0 * M_PI / 1024.0;
  double last_stamp = 0.0;
  double worst_stamp_error = 0.0;
  std::size_t matched = 0;
  std::vector<bool> seen(truth.scans.size(), false);
  for (const Received& r : link->scans) {
    EXPECT_EQ(r.scan.ranges.size(), 682u);
    EXPECT_FLOAT_EQ(r.scan.angle_min, static_cast<float>((44 - 384) * step));
    EXPECT_FLOAT_EQ(r.scan.angle_increment, static_cast<float>(step));
    EXPECT_FLOAT_EQ(r.scan.range_min, 0.02f);
    EXPECT_FLOAT_EQ(r.scan.range_max, 5.6f);
    EXPECT_FLOAT_EQ(r.scan.scan_time, 0.1f);
    const double stamp = r.scan.header.stamp.toSec();
    EXPECT_GT(stamp, last_stamp);
    last_stamp = stamp;
    // The truth scan acquired nearest the stamp.
    std::size_t best = 0;
    for (std::size_t i = 1; i < truth.scans.size(); ++i) {
      if (std::abs(truth.scans[i].acquisition - stamp) < std::abs(truth.scans[best].acquisition - stamp)) best = i;
    }
    const TruthScan& t = truth.scans[best];
    EXPECT_NEAR(stamp, t.acquisition, 0.005);
    worst_stamp_error = std::max(worst_stamp_error, std::abs(stamp - t.acquisition));
    EXPECT_FALSE(seen[best]) << "scan acquired at " << t.acquisition << " arrived twice";
    seen[best] = true;
    EXPECT_TRUE(t.fault == "none" || t.fault == "garbage" || t.fault == "delay") << t.fault << " scan published";
    ASSERT_EQ(t.ranges_mm.size(), r.scan.ranges.size());
    std::size_t different = 0;
    for (std::size_t i = 0; i < t.ranges_mm.size(); ++i) {
      const float expected = t.ranges_mm[i] == 0 ? INFINITY : static_cast<float>(t.ranges_mm[i] / 1000.0);
      if (r.scan.ranges[i] != expected) ++different;
    }
    EXPECT_EQ(different, 0u);
    ++matched;
  }
  // Every intact scan between the first and the last one received arrived.
  const double first = link->scans.front().scan.header.stamp.toSec();
  const double last = link->scans.back().scan.header.stamp.toSec();
  std::map<std::string, int> faults;
  for (std::size_t i = 0; i < truth.scans.size(); ++i) {
    const TruthScan& t = truth.scans[i];
    if (t.acquisition < first - 0.001 || t.acquisition > last + 0.001) continue;
    ++faults[t.fault];
    const bool intact = t.fault == "none" || t.fault == "garbage" || t.fault == "delay";
    EXPECT_EQ(seen[i], intact) << t.fault << " scan acquired at " << t.acquisition;
  }
  for (const char* fault : {"checksum", "truncate", "garbage", "delay", "unplug"}) {
    EXPECT_GE(faults[fault], 1) << "no " << fault << " fault within the run";
  }

  // Recovery: the first scan that arrived after the replug.
  double recovered = 0.0;
  for (const Received& r : link->scans) {
    if (r.arrival > truth.replugs[0]) {
      recovered = r.arrival - truth.replugs[0];
      break;
    }
  }
  ASSERT_GT(recovered, 0.0);
  EXPECT_LT(recovered, 2.0);

  // The diagnostics count every fault: at least those acquired 1.5 s before the last report
  // arrived (diagnostic_updater publishes once a second), at most those acquired before it.
  const auto count = [&](const char* key) { return std::stoi(link->diagnostics.count(key) ? link->diagnostics.at(key) : "-1"); };
  const auto faults_before = [&](const std::string& fault, double until) {
    int n = 0;
    for (const TruthScan& t : truth.scans) n += t.fault == fault && t.acquisition < until;
    return n;
  };
  const double report = link->diagnostics_arrival;
  for (const auto& [key, fault] : std::vector<std::pair<const char*, const char*>>{
           {"checksum errors", "checksum"}, {"truncated scans", "truncate"}, {"malformed frames", "garbage"},
           {"late scans", "delay"}}) {
    EXPECT_GE(count(key), faults_before(fault, report - 1.5)) << key;
    EXPECT_LE(count(key), faults_before(fault, report)) << key;
  }
  EXPECT_EQ(count("reconnects"), 1);
  std::printf("RESULT lrf_%s scans_received=%zu matched=%zu checksum=%d truncate=%d garbage=%d delay=%d unplug=%d "
              "diag_checksum=%d diag_truncated=%d diag_malformed=%d diag_late=%d reconnects=%d recovery_s=%.3f max_stamp_error_ms=%.2f "
              "driver_outage_s=%s\n",
              name.c_str(), link->scans.size(), matched, faults["checksum"], faults["truncate"], faults["garbage"],
              faults["delay"], faults["unplug"], count("checksum errors"), count("truncated scans"),
              count("malformed frames"), count("late scans"), count("reconnects"), recovered, worst_stamp_error * 1000.0,
              link->diagnostics["last outage s"].c_str());
}

TEST(LrfEmulator, ScansFaultsAndRecoveryOverPtyAndTcp) {
  ros::NodeHandle nh;
  ros::NodeHandle private_nh("~");
  std::map<std::string, Link> links;
  std::vector<ros::Subscriber> subscribers;
  for (const std::string name : {"pty", "tcp"}) {
    Link& link = links[name];
    ASSERT_TRUE(private_nh.getParam(name + "_truth", link.truth_path));
    subscribers.push_back(nh.subscribe<sensor_msgs::LaserScan>(
        "/" + name + "/scan", 100, [&link](const sensor_msgs::LaserScan::ConstPtr& msg) {
          std::lock_guard<std::mutex> lock(link.mutex);
          link.scans.push_back({*msg, sar_slam::core::scip::WallSeconds()});
        }));
    subscribers.push_back(nh.subscribe<diagnostic_msgs::DiagnosticArray>(
        "/" + name + "/diagnostics", 10, [&link](const diagnostic_msgs::DiagnosticArray::ConstPtr& msg) {
          for (const auto& status : msg->status) {
            if (status.name.find("SCIP laser") == std::string::npos) continue;
            std::lock_guard<std::mutex> lock(link.mutex);
            for (const auto& kv : status.values) link.diagnostics[kv.key] = kv.value;
            link.diagnostics_arrival = sar_slam::core::scip::WallSeconds();
          }
        }));
  }
  // Run until both devices came back and have scanned for 2.5 s more (the recovery window plus
  // a margin), with a deadline well inside the time limit.
  const double deadline = sar_slam::core::scip::WallSeconds() + 40.0;
  ros::Rate poll(20);
  while (ros::ok() && sar_slam::core::scip::WallSeconds() < deadline) {
    ros::spinOnce();
    bool done = true;
    for (auto& [name, link] : links) {
      const Truth truth = ReadTruth(link.truth_path);
      done = done && !truth.replugs.empty() && sar_slam::core::scip::WallSeconds() > truth.replugs[0] + 2.5;
    }
    if (done) break;
    poll.sleep();
  }
  for (auto& [name, link] : links) CheckLink(name, &link);
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "lrf_probe");
  return RUN_ALL_TESTS();
}
