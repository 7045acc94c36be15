// The laser driver's options and its conversion of SCIP scans to LaserScan, both ROS-free (the
// node in ros/lrf_driver.h loads the one and publishes the other).
#pragma once

#include "sar_slam/core/common/params.h"
#include "sar_slam/core/drivers/scip.h"
#include "sar_slam/core/drivers/scip_client.h"
#include "sar_slam/core/sensors/laser_scan.h"

#include <memory>
#include <string>

namespace sar_slam::core::drivers {

struct LrfDriverOptions {
  std::string transport = "serial";
  std::string port = "/dev/ttyACM0";
  int baud = 115200;
  std::string host = "192.168.0.10";
  int tcp_port = 10940;
  std::string frame_id = "base_laser";
  int start_step = -1;  ///< -1: PP's AMIN
  int end_step = -1;    ///< -1: PP's AMAX
  int cluster = 1;
  bool intensities = false;
  int tm_samples = 10;
  double answer_timeout = 1.0;
  double scan_timeout = 0.5;
  double reconnect_min = 0.1;
  double reconnect_max = 1.0;
  double late_margin = 0.02;
  double wait_for_device = 0.0;

  static const OptionSchema<LrfDriverOptions>& Schema();
  Status Validate() const { return Schema().Validate(*this); }

  /// The byte stream the options describe (not opened).
  std::unique_ptr<ByteStream> MakeStream() const;
  /// The scan request the options describe.
  ScanRequest MakeRequest() const;
};

/// A decoded scan as a LaserScan (REP-117): beam i is cluster i, centred at its middle step; the
/// angles come from PP (AFRT is straight ahead), time_increment from the steps per cluster and the
/// motor speed, scan_time from one revolution, range limits from DMIN/DMAX. Values below DMIN are
/// URG error codes: 0 ("nothing within range") becomes +inf (no return), any other code NaN.
/// @param stamp  host time of the first step, s (ScanRead::stamp).
LaserScan ToLaserScan(const scip::ScanFrame& frame, const scip::SensorSpec& spec, double stamp,
                      const std::string& frame_id);

}  // namespace sar_slam::core::drivers
