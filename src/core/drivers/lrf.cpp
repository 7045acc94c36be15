#include "sar_slam/core/drivers/lrf.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sar_slam::core::drivers {

const OptionSchema<LrfDriverOptions>& LrfDriverOptions::Schema() {
  using O = LrfDriverOptions;
  static const OptionSchema<O> schema =
      OptionSchema<O>()
          .String("transport", &O::transport, {"serial", "tcp"},
                  "serial: a USB/RS-232 URG (port, baud); tcp: an Ethernet Hokuyo (host, tcp_port)")
          .String("port", &O::port, {}, "serial device of the sensor")
          .Int("baud", &O::baud, Range::Closed(9600, 921600),
               "serial rate; one of 9600 19200 38400 57600 115200 230400 460800 500000 921600")
          .String("host", &O::host, {}, "address of an Ethernet sensor")
          .Int("tcp_port", &O::tcp_port, Range::Closed(1, 65535), "TCP port of an Ethernet sensor")
          .String("frame_id", &O::frame_id, {}, "frame of the published scans")
          .Int("start_step", &O::start_step, Range::Closed(-1, 9999), "first step to measure; -1: the sensor's AMIN")
          .Int("end_step", &O::end_step, Range::Closed(-1, 9999), "last step to measure; -1: the sensor's AMAX")
          .Int("cluster", &O::cluster, Range::Closed(1, 99), "adjacent steps merged into one beam")
          .Bool("intensities", &O::intensities, "request intensities too (ME instead of MD)")
          .Int("tm_samples", &O::tm_samples, Range::Closed(1, 100),
               "TM1 round trips at start-up for the clock offset; the shortest is used")
          .Double("answer_timeout", &O::answer_timeout, Range::OpenClosed(0.0, 10.0),
                  "s to wait for each start-up answer")
          .Double("scan_timeout", &O::scan_timeout, Range::OpenClosed(0.0, 10.0),
                  "s without a scan before the device counts as gone and is reconnected")
          .Double("reconnect_min", &O::reconnect_min, Range::OpenClosed(0.0, 60.0),
                  "first wait before a reconnection attempt, s; doubled after each failure")
          .Double("reconnect_max", &O::reconnect_max, Range::OpenClosed(0.0, 60.0), "longest wait between attempts, s")
          .Double("late_margin", &O::late_margin, Range::Closed(0.0, 10.0),
                  "a scan arriving more than this after its expected arrival counts as late, s")
          .Double("wait_for_device", &O::wait_for_device, Range::Closed(0.0, 600.0),
                  "s to keep trying at start-up before refusing to start (udev may create the port late); "
                  "0: the first failure stops the node")
          .Rule("baud is a standard serial rate", {"baud"},
                [](const O& o) {
                  const std::vector<int>& bauds = SerialStream::SupportedBauds();
                  return std::find(bauds.begin(), bauds.end(), o.baud) != bauds.end();
                })
          .Rule("start_step <= end_step unless either is -1", {"start_step", "end_step"},
                [](const O& o) { return o.start_step < 0 || o.end_step < 0 || o.start_step <= o.end_step; })
          .Rule("reconnect_min <= reconnect_max", {"reconnect_min", "reconnect_max"},
                [](const O& o) { return o.reconnect_min <= o.reconnect_max; })
          .Rule("a port for serial, a host for tcp", {"transport", "port", "host"},
                [](const O& o) { return o.transport == "serial" ? !o.port.empty() : !o.host.empty(); })
          .Rule("frame_id is not empty", {"frame_id"}, [](const O& o) { return !o.frame_id.empty(); });
  return schema;
}

std::unique_ptr<ByteStream> LrfDriverOptions::MakeStream() const {
  if (transport == "tcp") return std::make_unique<TcpStream>(host, tcp_port, answer_timeout);
  return std::make_unique<SerialStream>(port, baud);
}

ScanRequest LrfDriverOptions::MakeRequest() const {
  ScanRequest request;
  request.intensities = intensities;
  request.start_step = start_step;
  request.end_step = end_step;
  request.cluster = cluster;
  request.tm_samples = tm_samples;
  request.timeout = answer_timeout;
  return request;
}

LaserScan ToLaserScan(const scip::ScanFrame& frame, const scip::SensorSpec& spec, double stamp,
                      const std::string& frame_id) {
  const scip::ScanCommand& command = frame.command;
  LaserScan scan;
  scan.stamp = stamp;
  scan.frame_id = frame_id;
  scan.angle_min = static_cast<float>(spec.StepAngle(command.start_step + (command.cluster - 1) / 2.0));
  scan.angle_increment = static_cast<float>(command.cluster * 2.0 * M_PI / spec.ares);
  scan.time_increment = static_cast<float>(command.cluster * spec.StepTime());
  scan.scan_time = static_cast<float>(spec.ScanPeriod() * (command.interval + 1));
  scan.range_min = static_cast<float>(spec.dmin_mm / 1000.0);
  scan.range_max = static_cast<float>(spec.dmax_mm / 1000.0);
  scan.ranges.reserve(frame.ranges_mm.size());
  for (std::uint32_t mm : frame.ranges_mm) {
    if (mm >= static_cast<std::uint32_t>(spec.dmin_mm)) {
      scan.ranges.push_back(static_cast<float>(mm / 1000.0));
    } else {
      scan.ranges.push_back(mm == 0 ? std::numeric_limits<float>::infinity() : std::numeric_limits<float>::quiet_NaN());
    }
  }
  for (std::uint32_t value : frame.intensities) scan.intensities.push_back(static_cast<float>(value));
  return scan;
}

}  // namespace sar_slam::core::drivers
