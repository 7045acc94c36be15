// The device side of SCIP 2.0: a Hokuyo URG-04LX as a state machine, with no transport and no
// clock of its own, so the emulator tool (src/tools/scip_emulator.cpp) can put it behind a
// pseudo-terminal or a TCP socket and tests can drive it directly with a simulated clock.
//
// It answers SCIP2.0, VV, PP, II, BM, QT, RS, TM0/TM1/TM2 and MD/MS/ME (single and continuous),
// and can damage the scans it sends the ways a serial line does (fault injection), recording the
// true acquisition time and the fault of every scan so a test can check the driver against them.
#pragma once

#include "sar_slam/core/drivers/scip.h"

#include <cstdint>
#include <deque>
#include <functional>
#include <random>
#include <string>
#include <vector>

namespace sar_slam::core::scip {

/// What the emulator does to one scan.
enum class Fault {
  kNone,
  kChecksum,  ///< one data character changed: a block fails its checksum
  kTruncate,  ///< the scan is cut in the middle of a block and never terminated
  kGarbage,   ///< random printable bytes without a line end are sent just before the scan
  kDelay,     ///< the scan is sent late by ScipDeviceOptions::fault_delay
  kUnplug,    ///< the device disappears instead of sending it and comes back after unplug_time
};

/// "none", "checksum", "truncate", "garbage", "delay", "unplug".
const char* FaultName(Fault fault);

/// Ranges of the full measurable field (steps AMIN..AMAX) for the scan with the given index; a
/// value below DMIN is an error code (0: nothing within range).
using RangeSource = std::function<std::vector<std::uint32_t>(std::uint64_t scan_index)>;

struct ScipDeviceOptions {
  SensorSpec spec{"URG-04LX(Hokuyo Automatic Co.,Ltd.)", 20, 5600, 1024, 44, 725, 384, 600};
  std::string serial_number = "H0000001";
  /// The sensor clock at host time 0, ms (a real sensor counts from power-on).
  std::uint32_t clock_origin_ms = 123456;
  /// One-way link delay added to every command and every response, s, and the upper bound of
  /// uniform jitter added on top of it, per message.
  double latency = 0.0;
  double jitter = 0.0;
  /// Faults: every fault_period-th scan (0: none) gets the next fault of `faults`, in turn.
  int fault_period = 0;
  std::vector<Fault> faults;
  double fault_delay = 0.05;   ///< s, for Fault::kDelay
  double unplug_time = 1.0;    ///< s the device stays away for Fault::kUnplug
  std::uint64_t seed = 1;      ///< jitter and garbage
};

/// The truth about one scan the device produced.
struct ScanRecord {
  std::uint64_t index = 0;        ///< scan number since power-on
  double acquisition_time = 0.0;  ///< host time of the first requested step, s
  std::uint32_t timestamp_ms = 0; ///< what the scan's time line says
  Fault fault = Fault::kNone;
  std::vector<std::uint32_t> ranges_mm;  ///< the values sent, one per beam
};

class ScipDevice {
 public:
  /// @param source  supplies the ranges of each scan; must return AMAX - AMIN + 1 values.
  ScipDevice(ScipDeviceOptions options, RangeSource source);

  /// Bytes the host sent, arriving at host time `now` (s). Complete lines are answered.
  void Receive(std::string_view bytes, double now);
  /// Runs the device up to `now`: takes due scans and appends to `out` every byte due by then.
  /// @return true while the device is plugged in; false from an unplug fault until it is back.
  bool Step(double now, std::string* out);
  /// When Step next has something to do (a scan or a delayed response), host time, s.
  double NextEventTime() const;
  /// Powers the device back on after an unplug: pending output is lost, scanning stops, laser off.
  void Replug();

  bool plugged_in() const { return plugged_in_; }
  /// When an unplugged device returns, host time, s.
  double replug_time() const { return replug_time_; }
  /// Every scan produced so far (sent, damaged or lost).
  const std::vector<ScanRecord>& records() const { return records_; }
  const ScipDeviceOptions& options() const { return options_; }

 private:
  struct Pending {
    double due = 0.0;
    std::string bytes;
  };

  void Answer(const std::string& line, double now);
  void Send(std::string bytes, double now, double extra_delay = 0.0);
  void EmitScan(double acquisition_time);
  std::uint32_t SensorTime(double host_time) const;
  double Delay();

  ScipDeviceOptions options_;
  RangeSource source_;
  std::mt19937_64 rng_;
  std::string line_;  ///< command bytes received so far without their LF
  std::deque<Pending> pending_;
  double last_receive_ = 0.0;
  bool plugged_in_ = true;
  double replug_time_ = 0.0;
  bool laser_on_ = false;
  bool time_adjust_ = false;
  // The running scan command, if any.
  bool scanning_ = false;
  ScanCommand scan_;
  int scans_left_ = 0;  ///< for a finite count; 0 with count 0 means unlimited
  double next_scan_time_ = 0.0;
  int skip_ = 0;        ///< scans still to skip for the scan interval
  std::uint64_t scan_index_ = 0;
  std::size_t next_fault_ = 0;
  std::vector<ScanRecord> records_;
};

/// The scene of the emulator: a rectangular room of `width` x `depth` m with a pillar, the sensor
/// turning slowly about its centre (one degree per scan) so consecutive scans differ.
RangeSource RoomScene(const SensorSpec& spec, double width = 6.0, double depth = 4.0);

}  // namespace sar_slam::core::scip
