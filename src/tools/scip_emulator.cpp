// scip_emulator (--pty LINK | --tcp PORT) [options]
// A Hokuyo URG-04LX speaking SCIP 2.0 (sar_slam/core/drivers/scip_device.h), for testing the
// lrf_driver without hardware: scans of a small synthetic room over a pseudo-terminal or a
// loopback TCP port, with injectable faults. Arguments ROS adds when it is started from a launch
// file (__name:=..., __log:=...) are ignored.
#include "sar_slam/core/drivers/scip_emulator.h"
#include "sar_slam/core/io/text_fields.h"

#include <atomic>
#include <csignal>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>

namespace {

namespace scip = sar_slam::core::scip;

constexpr char kUsage[] =
    "usage: scip_emulator (--pty LINK | --tcp PORT) [options]\n"
    "  --pty LINK          serve on a pseudo-terminal; LINK becomes a symlink to its slave\n"
    "  --tcp PORT          serve on 127.0.0.1:PORT\n"
    "  --baud N            the rate the sensor speaks on the pty (0: any; default 0)\n"
    "  --latency S         one-way link delay of every message, s (default 0)\n"
    "  --jitter S          extra uniform delay up to S per message (default 0)\n"
    "  --faults LIST       comma-separated, applied in turn: checksum,truncate,garbage,delay,unplug\n"
    "  --fault-period N    every N-th scan gets the next fault (default 10)\n"
    "  --fault-delay S     lateness of a 'delay' fault, s (default 0.05)\n"
    "  --unplug-time S     how long an unplugged device stays away, s (default 1)\n"
    "  --truth FILE        write every scan and unplug/replug with host times to FILE\n"
    "  --duration S        stop after S seconds (default: run until SIGINT/SIGTERM)\n"
    "  --seed N            jitter and garbage seed (default 1)\n";

std::atomic<bool> g_stop{false};

void OnSignal(int) { g_stop = true; }

int UsageError(const std::string& message) {
  std::cerr << "scip_emulator: " << message << "\n" << kUsage;
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  scip::ScipDeviceOptions device;
  device.fault_period = 10;
  scip::EmulatorLink link;
  double duration = 0.0;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind("__", 0) == 0) continue;  // roslaunch's __name:=, __log:=
    if (arg == "-h" || arg == "--help") {
      std::cout << kUsage;
      return 0;
    }
    if (i + 1 >= argc) return UsageError(arg + " needs a value (or is unknown)");
    const std::string value = argv[++i];
    double number = 0.0;
    const bool numeric =
        sar_slam::core::ParseRealArgument(value, 0.0, std::numeric_limits<double>::max(), &number);
    if (arg == "--pty") {
      link.pty_link = value;
    } else if (arg == "--faults") {
      std::istringstream list(value);
      for (std::string name; std::getline(list, name, ',');) {
        const std::vector<scip::Fault> all = {scip::Fault::kChecksum, scip::Fault::kTruncate, scip::Fault::kGarbage,
                                              scip::Fault::kDelay, scip::Fault::kUnplug};
        bool known = false;
        for (scip::Fault fault : all) {
          if (name == scip::FaultName(fault)) {
            device.faults.push_back(fault);
            known = true;
          }
        }
        if (!known) return UsageError("unknown fault '" + name + "'");
      }
    } else if (arg == "--truth") {
      link.truth_log = value;
    } else if (!numeric) {
      return UsageError(arg + " needs a non-negative number, not '" + value + "'");
    } else if (arg == "--tcp") {
      link.tcp_port = static_cast<int>(number);
    } else if (arg == "--baud") {
      link.baud = static_cast<int>(number);
    } else if (arg == "--latency") {
      device.latency = number;
    } else if (arg == "--jitter") {
      device.jitter = number;
    } else if (arg == "--fault-period") {
      device.fault_period = static_cast<int>(number);
    } else if (arg == "--fault-delay") {
      device.fault_delay = number;
    } else if (arg == "--unplug-time") {
      device.unplug_time = number;
    } else if (arg == "--duration") {
      duration = number;
    } else if (arg == "--seed") {
      device.seed = static_cast<std::uint64_t>(number);
    } else {
      return UsageError("unknown option '" + arg + "'");
    }
  }
  if (link.pty_link.empty() == (link.tcp_port == 0)) return UsageError("give exactly one of --pty and --tcp");

  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  scip::ScipDevice sensor(device, scip::RoomScene(device.spec));
  scip::ScipEmulator emulator(&sensor, link);
  const sar_slam::core::Status opened = emulator.Open();
  if (!opened.ok()) {
    std::cerr << "scip_emulator: " << opened.message() << "\n";
    return 1;
  }
  std::cout << "scip_emulator: URG-04LX on "
            << (link.pty_link.empty() ? "127.0.0.1:" + std::to_string(link.tcp_port)
                                      : link.pty_link + " -> " + emulator.slave_name())
            << std::endl;
  const double until = duration > 0.0 ? scip::WallSeconds() + duration : INFINITY;
  const sar_slam::core::Status ran = emulator.Run(g_stop, until);
  if (!ran.ok()) {
    std::cerr << "scip_emulator: " << ran.message() << "\n";
    return 1;
  }
  std::cout << "scip_emulator: " << sensor.records().size() << " scans produced" << std::endl;
  return 0;
}
