#include "sar_slam/core/drivers/scip_device.h"

#include "sar_slam/core/sim/segment_world.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sar_slam::core::scip {
namespace {

std::string Info(const std::string& key, const std::string& value) {
  const std::string body = key + ":" + value;
  return body + ";" + Checksum(body);
}

// An information response: its lines carry their checksum after ';' already, so they are written
// as they are (FormatResponse would append a second one).
std::string InfoResponse(const std::string& echo, const std::vector<std::string>& lines) {
  std::string text = echo + "\n" + WithChecksum("00") + "\n";
  for (const std::string& line : lines) text += line + "\n";
  return text + "\n";
}

}  // namespace

const char* FaultName(Fault fault) {
  switch (fault) {
    case Fault::kNone: return "none";
    case Fault::kChecksum: return "checksum";
    case Fault::kTruncate: return "truncate";
    case Fault::kGarbage: return "garbage";
    case Fault::kDelay: return "delay";
    case Fault::kUnplug: return "unplug";
  }
  return "unknown";
}

ScipDevice::ScipDevice(ScipDeviceOptions options, RangeSource source)
    : options_(std::move(options)), source_(std::move(source)), rng_(options_.seed) {}

double ScipDevice::Delay() {
  if (options_.jitter <= 0.0) return options_.latency;
  return options_.latency + std::uniform_real_distribution<double>(0.0, options_.jitter)(rng_);
}

std::uint32_t ScipDevice::SensorTime(double host_time) const {
  const double ms = std::floor(host_time * 1000.0) + options_.clock_origin_ms;
  return static_cast<std::uint32_t>(static_cast<std::uint64_t>(std::max(0.0, ms)) % kTimestampModulus);
}

void ScipDevice::Send(std::string bytes, double now, double extra_delay) {
  // A serial line is first in, first out: nothing overtakes what was sent before it.
  double due = now + extra_delay + Delay();
  if (!pending_.empty()) due = std::max(due, pending_.back().due);
  pending_.push_back({due, std::move(bytes)});
}

void ScipDevice::Receive(std::string_view bytes, double now) {
  if (!plugged_in_) return;
  for (char c : bytes) {
    if (c == '\n' || c == '\r') {
      if (!line_.empty()) Answer(line_, now);
      line_.clear();
    } else if (line_.size() < 64) {
      line_ += c;
    }
  }
}

void ScipDevice::Answer(const std::string& line, double now) {
  const double t = now + Delay();  // the command reaches the device after the uplink delay
  const SensorSpec& spec = options_.spec;
  if (line == "SCIP2.0" || line == "BM" || line == "RS" || line == "QT") {
    if (line == "BM") laser_on_ = true;
    if (line == "QT" || line == "RS") {
      scanning_ = false;
      laser_on_ = false;
    }
    if (line == "RS") time_adjust_ = false;
    Send(FormatResponse(line, "00", {}), t);
  } else if (line == "VV") {
    Send(InfoResponse(line, {Info("VEND", "Hokuyo Automatic Co.,Ltd."), Info("PROD", "SOKUIKI Sensor URG-04LX"),
                             Info("FIRM", "3.3.00,08/04/16(20-4095[mm],240[deg])"), Info("PROT", "SCIP 2.0"),
                             Info("SERI", options_.serial_number)}),
         t);
  } else if (line == "PP") {
    std::vector<std::string> lines;
    for (const std::string& entry : FormatSpec(spec)) {
      lines.push_back(entry + ";" + Checksum(entry));
    }
    Send(InfoResponse(line, lines), t);
  } else if (line == "II") {
    Send(InfoResponse(line, {Info("MODL", spec.model), Info("LASR", laser_on_ ? "ON" : "OFF"),
                             Info("SCSP", "Initial(" + std::to_string(spec.scan_rpm) + "[rpm])"),
                             Info("MESM", scanning_ ? "Measuring" : "Idle"), Info("SBPS", "USB only"),
                             Info("STAT", "Sensor works well.")}),
         t);
  } else if (line == "TM0" || line == "TM2") {
    time_adjust_ = line == "TM0";
    if (time_adjust_) scanning_ = false;
    Send(FormatResponse(line, "00", {}), t);
  } else if (line == "TM1") {
    if (!time_adjust_) {
      Send(FormatResponse(line, "01", {}), t);  // not in time adjustment mode
    } else {
      Send(FormatResponse(line, "00", {Encode(SensorTime(t), 4).value()}), t);
    }
  } else if (line.size() >= 2 && line[0] == 'M' && (line[1] == 'D' || line[1] == 'S' || line[1] == 'E')) {
    const Result<ScanCommand> command = ParseScanCommand(line);
    std::string status = "00";
    if (!command.ok()) {
      status = "01";
    } else if (command.value().start_step < spec.amin || command.value().end_step > spec.amax) {
      status = "04";
    } else if (time_adjust_) {
      status = "0F";  // the device refuses to scan in time adjustment mode
    }
    Send(FormatResponse(line, status, {}), t);
    if (status != "00") return;
    scan_ = command.value();
    scanning_ = true;
    laser_on_ = true;
    scans_left_ = scan_.count;
    skip_ = 0;
    // The mirror turns all the time: the first scan is the next revolution to start.
    next_scan_time_ = std::ceil(t / spec.ScanPeriod()) * spec.ScanPeriod();
  } else {
    Send(FormatResponse(line, "0E", {}), t);  // unknown command
  }
}

void ScipDevice::EmitScan(double revolution_start) {
  const SensorSpec& spec = options_.spec;
  const double acquisition = revolution_start + scan_.start_step * spec.StepTime();
  const double done = revolution_start + (scan_.end_step + 1) * spec.StepTime();
  next_scan_time_ = revolution_start + spec.ScanPeriod();
  const std::uint64_t index = scan_index_++;
  if (skip_ > 0) {
    --skip_;
    return;
  }
  skip_ = scan_.interval;

  // Ranges of the requested steps, clustered: a cluster reports its smallest valid range (the
  // conservative reading for obstacle avoidance), or the first error code when none is valid.
  const std::vector<std::uint32_t> field = source_(index);
  ScanRecord record;
  record.index = index;
  record.acquisition_time = acquisition;
  record.timestamp_ms = SensorTime(acquisition);
  for (int first = scan_.start_step; first <= scan_.end_step; first += scan_.cluster) {
    std::uint32_t best = std::numeric_limits<std::uint32_t>::max();
    std::uint32_t error = 0;
    for (int step = first; step < std::min(first + scan_.cluster, scan_.end_step + 1); ++step) {
      const std::size_t i = static_cast<std::size_t>(step - spec.amin);
      const std::uint32_t value = i < field.size() ? field[i] : 0;
      if (value >= static_cast<std::uint32_t>(spec.dmin_mm)) {
        best = std::min(best, value);
      } else if (step == first) {
        error = value;
      }
    }
    std::uint32_t value = best == std::numeric_limits<std::uint32_t>::max() ? error : best;
    if (scan_.encoding == ScanEncoding::kRange2) value = std::min<std::uint32_t>(value, 4095);
    record.ranges_mm.push_back(value);
  }
  std::vector<std::uint32_t> intensities;
  if (scan_.encoding == ScanEncoding::kRangeIntensity3) {
    for (std::uint32_t r : record.ranges_mm) intensities.push_back(r == 0 ? 0 : 1000000u / (r + 100));
  }

  ScanCommand echo = scan_;
  if (scan_.count > 0) {
    --scans_left_;
    echo.count = scans_left_;
    if (scans_left_ == 0) scanning_ = false;
  }
  std::string bytes = FormatResponse(FormatScanCommand(echo), "99",
                                     FormatScanLines(echo, record.timestamp_ms, record.ranges_mm, intensities).value());

  if (options_.fault_period > 0 && !options_.faults.empty() && (index + 1) % options_.fault_period == 0) {
    record.fault = options_.faults[next_fault_++ % options_.faults.size()];
  }
  double extra = 0.0;
  switch (record.fault) {
    case Fault::kNone: break;
    case Fault::kChecksum: {
      // Change one data character by one step of the alphabet: its block's sum changes by 1 mod 64.
      const std::size_t header = bytes.find('\n', bytes.find('\n', bytes.find('\n') + 1) + 1) + 1;
      const std::size_t block_end = bytes.find('\n', header);  // its checksum is at block_end - 1
      char& c = bytes[std::min(header + 10, block_end - 2)];
      c = static_cast<char>(((c - 0x30 + 1) & 0x3F) + 0x30);
      break;
    }
    case Fault::kTruncate: bytes.resize(bytes.size() / 2); break;
    case Fault::kGarbage: {
      std::string noise;
      for (int i = 0; i < 24; ++i) noise += static_cast<char>(std::uniform_int_distribution<int>(0x21, 0x7E)(rng_));
      bytes = noise + bytes;
      break;
    }
    case Fault::kDelay: extra = options_.fault_delay; break;
    case Fault::kUnplug:
      records_.push_back(std::move(record));
      plugged_in_ = false;
      replug_time_ = done + options_.unplug_time;
      pending_.clear();
      scanning_ = false;
      laser_on_ = false;
      time_adjust_ = false;
      line_.clear();
      return;
  }
  records_.push_back(std::move(record));
  Send(std::move(bytes), done, extra);
}

bool ScipDevice::Step(double now, std::string* out) {
  if (!plugged_in_) return false;
  const double scan_duration = (scan_.end_step + 1) * options_.spec.StepTime();
  while (scanning_ && next_scan_time_ + scan_duration <= now) {
    EmitScan(next_scan_time_);
    if (!plugged_in_) return false;
  }
  while (!pending_.empty() && pending_.front().due <= now) {
    *out += pending_.front().bytes;
    pending_.pop_front();
  }
  return true;
}

double ScipDevice::NextEventTime() const {
  if (!plugged_in_) return replug_time_;
  double next = std::numeric_limits<double>::infinity();
  if (!pending_.empty()) next = pending_.front().due;
  if (scanning_) next = std::min(next, next_scan_time_ + (scan_.end_step + 1) * options_.spec.StepTime());
  return next;
}

void ScipDevice::Replug() {
  plugged_in_ = true;
  pending_.clear();
  line_.clear();
  scanning_ = false;
  laser_on_ = false;
  time_adjust_ = false;
}

RangeSource RoomScene(const SensorSpec& spec, double width, double depth) {
  SegmentWorld world;
  world.AddBox({-width / 2, -depth / 2}, {width / 2, depth / 2});
  world.AddBox({1.0, 0.6}, {1.4, 1.0});  // a pillar, so the scan is not symmetric
  return [world, spec](std::uint64_t index) {
    const double yaw = static_cast<double>(index % 360) * M_PI / 180.0;
    const Eigen::Vector2d origin(0.3, -0.2);
    std::vector<std::uint32_t> ranges;
    for (int step = spec.amin; step <= spec.amax; ++step) {
      const std::optional<double> r = world.CastRay(origin, yaw + spec.StepAngle(step), spec.dmax_mm / 1000.0);
      // Nothing within DMAX reads error code 0; the room is small enough that it never happens
      // along a wall, but a bigger scene would show it.
      ranges.push_back(r ? std::max<std::uint32_t>(static_cast<std::uint32_t>(std::lround(*r * 1000.0)),
                                                   static_cast<std::uint32_t>(spec.dmin_mm))
                         : 0u);
    }
    return ranges;
  };
}

}  // namespace sar_slam::core::scip
