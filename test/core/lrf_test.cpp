// The laser driver's options (bad parameters refuse to start, naming the fix) and the conversion
// of a SCIP scan to a REP-117 LaserScan.
#include "sar_slam/core/drivers/lrf.h"

#include <gtest/gtest.h>

#include <cmath>

namespace sar_slam::core::drivers {
namespace {

TEST(LrfDriverOptions, DefaultsAreValid) {
  EXPECT_TRUE(LrfDriverOptions().Validate().ok()) << LrfDriverOptions().Validate().message();
  EXPECT_EQ(LrfDriverOptions().MakeStream()->Describe(), "serial /dev/ttyACM0 at 115200 baud");
}

TEST(LrfDriverOptions, BadParametersAreNamed) {
  ParamMap params;
  params.Set("baud", std::int64_t{115201});
  params.Set("transport", std::string("usb"));
  params.Set("start_step", std::int64_t{700});
  params.Set("end_step", std::int64_t{100});
  params.Set("prot", std::string("/dev/ttyACM1"));
  const Result<LrfDriverOptions> options = LoadOptions<LrfDriverOptions>(params, "");
  ASSERT_FALSE(options.ok());
  const std::string error = options.error();
  EXPECT_NE(error.find("'transport'"), std::string::npos) << error;
  EXPECT_NE(error.find("'prot'"), std::string::npos) << error;  // misspelt key, with a suggestion
  // Rules run once every value is valid on its own.
  ParamMap rules;
  rules.Set("baud", std::int64_t{115201});
  rules.Set("start_step", std::int64_t{700});
  rules.Set("end_step", std::int64_t{100});
  const std::string rule_error = LoadOptions<LrfDriverOptions>(rules, "").error();
  EXPECT_NE(rule_error.find("baud is a standard serial rate: 'baud' = 115201"), std::string::npos) << rule_error;
  EXPECT_NE(rule_error.find("start_step <= end_step"), std::string::npos) << rule_error;
}

TEST(LrfScan, HandComputedGeometryAndErrorCodes) {
  const scip::SensorSpec spec{"URG-04LX", 20, 5600, 1024, 44, 725, 384, 600};
  scip::ScanFrame frame;
  frame.command.start_step = 380;
  frame.command.end_step = 387;
  frame.command.cluster = 2;  // 4 beams centred on steps 380.5, 382.5, 384.5, 386.5
  frame.ranges_mm = {1500, 0, 7, 5600};
  const LaserScan scan = ToLaserScan(frame, spec, 12.5, "base_laser");
  const double step = 2.0 * M_PI / 1024.0;
  EXPECT_FLOAT_EQ(scan.angle_min, static_cast<float>(-3.5 * step));
  EXPECT_FLOAT_EQ(scan.angle_increment, static_cast<float>(2.0 * step));
  EXPECT_FLOAT_EQ(scan.time_increment, static_cast<float>(2.0 * 0.1 / 1024.0));
  EXPECT_FLOAT_EQ(scan.scan_time, 0.1f);
  EXPECT_FLOAT_EQ(scan.range_min, 0.02f);
  EXPECT_FLOAT_EQ(scan.range_max, 5.6f);
  EXPECT_DOUBLE_EQ(scan.stamp, 12.5);
  EXPECT_EQ(scan.frame_id, "base_laser");
  ASSERT_EQ(scan.ranges.size(), 4u);
  EXPECT_FLOAT_EQ(scan.ranges[0], 1.5f);
  EXPECT_TRUE(std::isinf(scan.ranges[1]) && scan.ranges[1] > 0);  // code 0: nothing within range
  EXPECT_TRUE(std::isnan(scan.ranges[2]));                         // any other code: invalid
  EXPECT_FLOAT_EQ(scan.ranges[3], 5.6f);
  EXPECT_EQ(ValidateScan(scan), "");
}

}  // namespace
}  // namespace sar_slam::core::drivers
