#include "sar_slam/core/sim/simulator.h"

#include "../support/datasets.h"

#include <gtest/gtest.h>

namespace sar_slam::core {
namespace {

SceneSpec OfficeLoop() { return LoadScene(test::SourcePath("config/scenes/office_loop.yaml")).value(); }

TEST(Simulator, SensorRatesAndStampsInSimulatedTime) {
  SimulatorOptions o;
  o.stereo_rate = 0.0;
  Simulator sim(OfficeLoop(), o);
  int laser = 0, odom = 0, stereo = 0;
  SimTick last;
  for (int i = 0; i < 150; ++i) {  // 3 s at 50 Hz
    last = sim.Step();
    laser += last.laser_due;
    odom += last.odom_due;
    stereo += last.stereo_due;
  }
  EXPECT_EQ(laser, 30);
  EXPECT_EQ(odom, 75);
  EXPECT_EQ(stereo, 0);
  EXPECT_DOUBLE_EQ(last.stamp, 1700000000.0 + 3.0);
  const LaserScan scan = sim.Scan();
  EXPECT_EQ(scan.ranges.size(), 683u);
  EXPECT_DOUBLE_EQ(scan.stamp, last.stamp);
}

TEST(Simulator, BadOptionsAreRefusedNamingTheKey) {
  SimulatorOptions o;
  o.laser = "velodyne";
  o.camera.baseline = 0.0;
  try {
    Simulator sim(OfficeLoop(), o);
    FAIL() << "accepted bad options";
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("'laser'"), std::string::npos) << message;
    EXPECT_NE(message.find("'camera/baseline'"), std::string::npos) << message;
  }
}

TEST(Simulator, SameSeedSameRunAndTheRouteIsDrivenWithoutCollision) {
  SimulatorOptions o;
  o.stereo_rate = 0.0;
  const SceneSpec scene = OfficeLoop();
  const auto route = LoadRoute(test::SourcePath("config/scenes/routes/office_loop.yaml")).value();
  auto run = [&](int seed) {
    o.seed = seed;
    Simulator sim(scene, o);
    WaypointFollower follower({route.front()}, sim.robot().profile().max_speed, sim.robot().profile().max_turn_rate);
    std::vector<float> ranges;
    for (int i = 0; i < 1500 && !follower.done(); ++i) {  // at most 30 s
      const auto [v, w] = follower.Command(sim.robot().truth());
      sim.SetCommand(v, w);
      if (sim.Step().laser_due) {
        const LaserScan s = sim.Scan();
        ranges.insert(ranges.end(), s.ranges.begin(), s.ranges.end());
      }
    }
    EXPECT_TRUE(follower.done()) << "first waypoint not reached in 30 s";
    EXPECT_EQ(sim.robot().collisions(), 0u);
    return std::make_pair(ranges, sim.robot().odom());
  };
  const auto a = run(3), b = run(3), c = run(4);
  EXPECT_EQ(a.first, b.first);
  EXPECT_EQ(a.second.x, b.second.x);
  EXPECT_NE(a.first, c.first);
}

}  // namespace
}  // namespace sar_slam::core
