// The host side of a SCIP 2.0 session over a ByteStream: the start-up sequence (QT, SCIP2.0, VV,
// PP, II, TM clock calibration, MD/ME), reading continuous scans with every fault classified, and
// QT/RS at the end. Blocking, with timeouts: the ROS driver runs it in its own reader thread.
#pragma once

#include "sar_slam/core/common/status.h"
#include "sar_slam/core/drivers/byte_stream.h"
#include "sar_slam/core/drivers/scip.h"
#include "sar_slam/core/drivers/sensor_clock.h"

#include <functional>
#include <map>
#include <string>

namespace sar_slam::core::drivers {

/// What the client asks the sensor for.
struct ScanRequest {
  bool intensities = false;  ///< ME instead of MD
  int start_step = 44;       ///< clamped to PP's AMIN..AMAX at start-up; -1 = AMIN
  int end_step = 725;        ///< -1 = AMAX
  int cluster = 1;
  int tm_samples = 10;       ///< TM1 round trips for the clock offset (the shortest is kept)
  double timeout = 1.0;      ///< s to wait for each start-up answer
};

/// What start-up learnt.
struct SessionInfo {
  std::map<std::string, std::string> version;  ///< VV
  std::map<std::string, std::string> state;    ///< II
  scip::SensorSpec spec;                       ///< PP
  scip::ScanCommand command;                   ///< the MD/ME command running
  double best_round_trip = 0.0;                ///< of the TM calibration, s
};

/// The outcome of waiting for one scan.
enum class ReadKind {
  kScan,          ///< a scan decoded
  kChecksum,      ///< a scan whose status or a data block failed its checksum: dropped
  kTruncated,     ///< a scan with fewer data characters than its command asks for: dropped
  kMalformed,     ///< bytes that are no response (garbage, a damaged echo): skipped
  kErrorStatus,   ///< the sensor answered an error status instead of data
  kTimeout,       ///< nothing complete within the timeout
  kDisconnected,  ///< the stream failed: reconnect
};

const char* ReadKindName(ReadKind kind);

struct ScanRead {
  ReadKind kind = ReadKind::kTimeout;
  scip::ScanFrame frame;   ///< kScan only
  double stamp = 0.0;      ///< kScan: host time of the first step, from the sensor clock
  double received = 0.0;   ///< host time the scan's last byte was read
  std::string problem;     ///< why, for every kind but kScan
};

class ScipClient {
 public:
  /// @param stream  an opened stream; the client does not own it.
  /// @param now     the host clock, s (the ROS node passes ros::WallTime, tests a fake).
  ScipClient(ByteStream* stream, std::function<double()> now);

  /// Runs the start-up sequence and starts continuous scanning.
  /// @return what the sensor reported, or the first problem with a hint on what to fix (no answer
  ///         at all: wrong device or baud rate; an invalid spec; a refused scan command).
  Result<SessionInfo> Start(const ScanRequest& request);
  /// Waits up to `timeout` s for the next scan; acknowledgements and answers to other commands
  /// are skipped.
  ScanRead ReadScan(double timeout);
  /// Stops scanning and resets the sensor (QT, RS), best effort with a short timeout each.
  void Stop();

  /// Bytes the framer discarded because no response ended within its bound.
  std::size_t discarded_bytes() const { return framer_.discarded_bytes(); }

 private:
  Result<scip::Response> Command(const std::string& line, double timeout);
  ScanRead Classify(const std::string& framed, double received);

  ByteStream* stream_;
  std::function<double()> now_;
  scip::ResponseFramer framer_;
  SensorClock clock_;
  std::size_t bytes_seen_ = 0;  ///< since the stream opened: to tell "silent" from "speaks garbage"
};

}  // namespace sar_slam::core::drivers
