// The emulated URG-04LX against the host-side SCIP parser, on a simulated clock.
#include "sar_slam/core/drivers/scip_device.h"

#include <gtest/gtest.h>

#include <cmath>

namespace sar_slam::core::scip {
namespace {

// A constant field: step s reads 1000 + s mm, so clustering and slicing are checkable by hand.
RangeSource Ramp(const SensorSpec& spec) {
  return [spec](std::uint64_t) {
    std::vector<std::uint32_t> ranges;
    for (int step = spec.amin; step <= spec.amax; ++step) ranges.push_back(1000u + static_cast<std::uint32_t>(step));
    return ranges;
  };
}

// Everything the device sends up to `until`, framed and parsed.
std::vector<Response> RunDevice(ScipDevice* device, double from, double until, ResponseFramer* framer,
                                std::vector<std::string>* rejected = nullptr) {
  std::string bytes;
  for (double t = from; t <= until; t += 0.001) device->Step(t, &bytes);
  framer->Push(bytes);
  std::vector<Response> responses;
  while (auto framed = framer->Next()) {
    Result<Response> r = ParseResponse(*framed);
    if (r.ok()) {
      responses.push_back(r.value());
    } else if (rejected) {
      rejected->push_back(r.error());
    }
  }
  return responses;
}

TEST(ScipDevice, AnswersTheStartupSequence) {
  ScipDeviceOptions options;
  ScipDevice device(options, Ramp(options.spec));
  ResponseFramer framer;
  device.Receive("SCIP2.0\nVV\nPP\nII\nXX\n", 0.0);
  const std::vector<Response> r = RunDevice(&device, 0.0, 0.01, &framer);
  ASSERT_EQ(r.size(), 5u);
  EXPECT_EQ(r[0].echo, "SCIP2.0");
  EXPECT_EQ(r[0].status, "00");
  EXPECT_EQ(ParseInfo(r[1]).value().at("PROT"), "SCIP 2.0");
  const SensorSpec spec = ParseSpec(ParseInfo(r[2]).value()).value();
  EXPECT_EQ(spec.amin, 44);
  EXPECT_EQ(spec.amax, 725);
  EXPECT_EQ(spec.afrt, 384);
  EXPECT_EQ(spec.dmax_mm, 5600);
  EXPECT_EQ(ParseInfo(r[3]).value().at("LASR"), "OFF");
  EXPECT_EQ(r[4].status, "0E");  // unknown command
}

TEST(ScipDevice, TimeAdjustmentReportsTheSensorClock) {
  ScipDeviceOptions options;
  options.clock_origin_ms = 5000;
  ScipDevice device(options, Ramp(options.spec));
  ResponseFramer framer;
  device.Receive("TM1\n", 0.0);   // refused outside the adjustment mode
  device.Receive("TM0\n", 0.0);
  device.Receive("TM1\n", 1.2345);
  device.Receive("TM2\n", 1.3);
  const std::vector<Response> r = RunDevice(&device, 0.0, 1.31, &framer);
  ASSERT_EQ(r.size(), 4u);
  EXPECT_EQ(r[0].status, "01");
  EXPECT_EQ(ParseTime(r[2]).value(), 5000u + 1234u);
  EXPECT_EQ(r[3].status, "00");
}

TEST(ScipDevice, ContinuousMdSendsClusteredScansAtTheScanRate) {
  ScipDeviceOptions options;
  options.clock_origin_ms = 0;
  ScipDevice device(options, Ramp(options.spec));
  ResponseFramer framer;
  device.Receive("MD0044005003000\n", 0.0);  // steps 44..50 in clusters of 3: {44,45,46} {47,48,49} {50}
  const std::vector<Response> r = RunDevice(&device, 0.0, 0.25, &framer);
  ASSERT_EQ(r.size(), 4u);  // the acknowledgement, then revolutions starting at 0, 0.1 and 0.2 s
  EXPECT_EQ(r[0].status, "00");
  for (int k = 0; k < 3; ++k) {
    const ScanFrame scan = ParseScan(r[1 + k]).value();
    EXPECT_EQ(scan.ranges_mm, (std::vector<std::uint32_t>{1044, 1047, 1050}));  // the smallest of each cluster
    // First requested step 44 of 1024 in a 0.1 s revolution: 4.297 ms after the revolution starts.
    EXPECT_EQ(scan.timestamp_ms, static_cast<std::uint32_t>(100 * k + 4));
  }
  ASSERT_EQ(device.records().size(), 3u);
  EXPECT_DOUBLE_EQ(device.records()[1].acquisition_time, 0.1 + 44 * 0.1 / 1024);
}

TEST(ScipDevice, FiniteScanCountsDownInTheEcho) {
  ScipDeviceOptions options;
  ScipDevice device(options, Ramp(options.spec));
  ResponseFramer framer;
  device.Receive("MD0044072501002\n", 0.0);
  const std::vector<Response> r = RunDevice(&device, 0.0, 0.5, &framer);
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(r[1].echo, "MD0044072501001");
  EXPECT_EQ(r[2].echo, "MD0044072501000");
  EXPECT_EQ(ParseScan(r[2]).value().ranges_mm.size(), 682u);
}

TEST(ScipDevice, RefusesStepsOutsideTheField) {
  ScipDeviceOptions options;
  ScipDevice device(options, Ramp(options.spec));
  ResponseFramer framer;
  device.Receive("MD0000072501000\n", 0.0);
  const std::vector<Response> r = RunDevice(&device, 0.0, 0.3, &framer);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].status, "04");
}

TEST(ScipDevice, InjectedFaultsDamageOnlyTheirScan) {
  ScipDeviceOptions options;
  options.fault_period = 2;  // scans 1, 3, 5 (0-based) are damaged
  options.faults = {Fault::kChecksum, Fault::kTruncate, Fault::kGarbage};
  ScipDevice device(options, RoomScene(options.spec));
  ResponseFramer framer;
  framer.SetResyncPrefix("MD00440725010");
  device.Receive("MD0044072501000\n", 0.0);
  std::vector<std::string> rejected;
  const std::vector<Response> r = RunDevice(&device, 0.0, 0.75, &framer, &rejected);
  ASSERT_EQ(device.records().size(), 7u);
  std::vector<std::uint32_t> decoded_stamps;
  std::size_t failed = 0;
  for (std::size_t i = 1; i < r.size(); ++i) {
    const Result<ScanFrame> scan = ParseScan(r[i]);
    if (scan.ok()) {
      decoded_stamps.push_back(scan.value().timestamp_ms);
    } else {
      ++failed;
    }
  }
  // Scan 1 fails a checksum and scan 3 is cut short: both are lost. The garbage before scan 5 is
  // rejected on its own and scan 5 itself decodes.
  std::vector<std::uint32_t> expected;
  for (int k : {0, 2, 4, 5, 6}) expected.push_back(device.records()[static_cast<std::size_t>(k)].timestamp_ms);
  EXPECT_EQ(decoded_stamps, expected);
  EXPECT_EQ(failed + rejected.size(), 3u);
  EXPECT_EQ(device.records()[5].fault, Fault::kGarbage);
}

TEST(ScipDevice, UnplugLosesTheScanAndComesBackAfterTheGap) {
  ScipDeviceOptions options;
  options.fault_period = 3;
  options.faults = {Fault::kUnplug};
  options.unplug_time = 1.0;
  ScipDevice device(options, RoomScene(options.spec));
  device.Receive("MD0044072501000\n", 0.0);
  std::string bytes;
  double t = 0.0;
  for (; t < 0.5 && device.Step(t, &bytes); t += 0.001) {
  }
  EXPECT_FALSE(device.plugged_in());
  EXPECT_NEAR(device.replug_time(), 0.2 + 726 * 0.1 / 1024 + 1.0, 1e-9);
  device.Replug();
  std::string after;
  EXPECT_TRUE(device.Step(device.replug_time() + 1.0, &after));
  EXPECT_TRUE(after.empty());  // scanning stopped: the host must start it again
}

}  // namespace
}  // namespace sar_slam::core::scip
