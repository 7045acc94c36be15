// The SCIP 2.0 emulator's transports: a ScipDevice served over a pseudo-terminal (openpty(3), with
// a stable symlink to its slave side, the way udev names /dev/ttyACM0) or over a TCP socket on the
// loopback interface. An unplug fault closes the transport (the pty and its link vanish, the TCP
// port stops listening) until the device comes back. Every scan and every unplug/replug is
// written to a truth log for tests:
//   scan,INDEX,ACQUISITION_TIME,TIMESTAMP_MS,FAULT,R0 R1 ... (mm)
//   unplug,TIME   replug,TIME      (host times: CLOCK_REALTIME seconds, as ros::WallTime)
#pragma once

#include "sar_slam/core/common/status.h"
#include "sar_slam/core/drivers/scip_device.h"

#include <atomic>
#include <cstdio>
#include <string>

namespace sar_slam::core::scip {

struct EmulatorLink {
  std::string pty_link;  ///< path of the symlink to the pty slave ("" for TCP)
  int tcp_port = 0;      ///< loopback port to listen on (0 for a pty)
  /// The baud rate the emulated sensor speaks on the pty; a host that sets another rate receives
  /// noise, as from a real serial line at the wrong rate. 0: any rate.
  int baud = 0;
  std::string truth_log;  ///< "" for none
};

/// Host time for the emulator and the driver alike: CLOCK_REALTIME, seconds.
double WallSeconds();

class ScipEmulator {
 public:
  ScipEmulator(ScipDevice* device, EmulatorLink link);
  ~ScipEmulator();
  ScipEmulator(const ScipEmulator&) = delete;
  ScipEmulator& operator=(const ScipEmulator&) = delete;

  /// Creates the pty and its link, or starts listening. @return ok, or what failed.
  Status Open();
  /// Serves until `stop` becomes true or `until` (host time, s) passes.
  Status Run(const std::atomic<bool>& stop, double until);
  /// The pty slave's name (/dev/pts/N) while plugged in.
  const std::string& slave_name() const { return slave_name_; }

 private:
  Status OpenTransport();
  void CloseTransport();
  void Log(const std::string& line);
  void LogNewRecords();
  void Serve(double now);

  ScipDevice* device_;
  EmulatorLink link_;
  int master_ = -1;
  int slave_ = -1;   ///< kept open so the host's close/reopen loses no bytes and no hang-up is seen
  int listen_ = -1;
  int client_ = -1;
  std::string slave_name_;
  std::FILE* log_ = nullptr;
  std::size_t logged_records_ = 0;
};

}  // namespace sar_slam::core::scip
