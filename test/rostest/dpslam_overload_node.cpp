// Test node of dpslam_overload.test: the dpslam node given scans faster than it can process them.
//
// The robot stands in the harness's square room. After one scan (the first, which only seeds the
// particles), a burst of kBurst scans is published at once. With 1000 particles each scan takes the
// filter a good part of a second (the test prints the figure from /diagnostics), while the
// burst reaches the node within milliseconds; the node keeps at most 4 scans waiting
// (kPendingScans), so the older scans of the burst must be dropped and counted as `busy`. Exact,
// whatever the timing: every scan is received and accounted for (processed or busy), at most 4
// wait, so no more than kBurst - 4 are dropped; the newest scan is never dropped, so the last
// /dpslam/pose carries its stamp; and the poses come out in stamp order. The one timing assumption,
// that the first scan of the burst is still in the filter when the fifth arrives, holds by a wide
// margin (the test prints both).
#include "sar_slam/ros/dpslam_node.h"

#include "../support/dpslam_harness.h"

#include <gtest/gtest.h>
#include <ros/ros.h>

#include <iostream>
#include <string>

namespace sar_slam::ros_bridge {
namespace {

using test::Harness;

constexpr std::size_t kBurst = 12;
constexpr std::size_t kPending = DpSlamNode::kPendingScans;
constexpr double kCatchUpSeconds = 90.0;

Harness* harness = nullptr;

TEST(DpSlamOverload, ABurstIsDroppedAsBusyAndCountedAndTheNewestScanIsProcessed) {
  Harness& h = *harness;
  ASSERT_TRUE(h.WaitFor([&] { return h.diagnostics_received > 0; })) << "no diagnostics from the dpslam node";
  ASSERT_TRUE(h.WaitFor([&] { return h.scan_pub.getNumSubscribers() > 0 && h.tf_pub.getNumSubscribers() > 1; }));
  h.t0 = ros::Time::now();
  test::PublishStandingRobot(h);
  h.Send(h.Scan(h.Stamp(0.0)));
  ASSERT_EQ(h.Count("scans processed"), 1u);

  const ros::WallTime burst_start = ros::WallTime::now();
  for (std::size_t i = 1; i <= kBurst; ++i) {
    h.scan_pub.publish(h.Scan(h.Stamp(0.1 * static_cast<double>(i))));
    ++h.sent;
  }
  ASSERT_TRUE(h.WaitFor([&] { return h.Count("scans received") == h.sent; }));
  const double arrival_seconds = (ros::WallTime::now() - burst_start).toSec();
  ASSERT_TRUE(h.WaitFor([&] { return h.Accounted() && h.Count("scans waiting for tf") == 0; }, kCatchUpSeconds))
      << "the burst was not worked off within " << kCatchUpSeconds << " s";
  ASSERT_TRUE(h.WaitFor([&] { return h.pose_stamps.size() == h.Count("scans processed"); }));

  const std::uint64_t processed = h.Count("scans processed"), busy = h.Count("dropped: busy");
  std::cout << "burst of " << kBurst << " scans: all received " << arrival_seconds << " s after the first was sent; "
            << processed - 1 << " processed, " << busy << " dropped as busy; processing took "
            << h.diagnostics["processing time mean ms"] << " ms a scan (max "
            << h.diagnostics["processing time max ms"] << " ms)\n";
  EXPECT_EQ(h.Count("scans received"), kBurst + 1);
  EXPECT_EQ(h.Count("scans dropped"), busy) << "a drop for another reason than busy";
  EXPECT_EQ(processed + busy, kBurst + 1);
  EXPECT_GE(busy, 1u) << "no scan of the burst was dropped: the filter kept up, so the test did not overload it";
  EXPECT_LE(busy, kBurst - kPending) << "more dropped than a queue of " << kPending << " explains";
  ASSERT_FALSE(h.pose_stamps.empty());
  // The node keeps stamps as double seconds: equal within a microsecond.
  EXPECT_NEAR((h.pose_stamps.back() - h.Stamp(0.1 * static_cast<double>(kBurst))).toSec(), 0.0, 1e-6)
      << "the newest scan was not processed";
  for (std::size_t i = 1; i < h.pose_stamps.size(); ++i) {
    EXPECT_LT(h.pose_stamps[i - 1], h.pose_stamps[i]) << "pose " << i << " out of stamp order";
  }

  // Still up: a scan after the burst is processed like any other.
  h.Send(h.Scan(h.Stamp(0.1 * static_cast<double>(kBurst + 1))));
  ASSERT_TRUE(h.WaitFor([&] { return h.Count("scans processed") == processed + 1; }, kCatchUpSeconds));
}

}  // namespace
}  // namespace sar_slam::ros_bridge

int main(int argc, char** argv) {
  ros::init(argc, argv, "dpslam_overload_test");
  ::testing::InitGoogleTest(&argc, argv);
  sar_slam::test::Harness harness;
  sar_slam::ros_bridge::harness = &harness;
  return RUN_ALL_TESTS();
}
