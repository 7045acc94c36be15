// The host side of SCIP (ScipClient over SerialStream and TcpStream) against the emulator in a
// thread, over a real pseudo-terminal and a real loopback socket, and the sensor clock mapping.
#include "sar_slam/core/drivers/scip_client.h"
#include "sar_slam/core/drivers/scip_emulator.h"
#include "sar_slam/core/drivers/sensor_clock.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <atomic>
#include <cmath>
#include <thread>

namespace sar_slam::core::drivers {
namespace {

TEST(SensorClock, CristianMidpointOfTheShortestRoundTrip) {
  SensorClock clock;
  clock.AddSample(10.000, 10.020, 5000);  // 20 ms round trip
  clock.AddSample(11.000, 11.004, 6002);  // 4 ms: kept
  clock.AddSample(12.000, 12.010, 7000);  // longer again: ignored
  EXPECT_DOUBLE_EQ(clock.best_round_trip(), 11.004 - 11.000);
  EXPECT_NEAR(clock.offset(), 11.002 - 6.0025, 1e-9);
  EXPECT_NEAR(clock.HostTime(6102), 11.002 + 0.100, 1e-9);
}

TEST(SensorClock, UnwrapsThe24BitCounter) {
  SensorClock clock;
  const std::uint32_t near_wrap = scip::kTimestampModulus - 50;
  clock.AddSample(0.0, 0.0, near_wrap);
  const double before = clock.HostTime(near_wrap - 10);  // a little back is back, not 4.66 h ahead
  const double after = clock.HostTime(50);                // across the wrap: 100 ms later
  EXPECT_NEAR(after - before, 0.110, 1e-9);
  EXPECT_NEAR(clock.HostTime(150) - after, 0.100, 1e-9);
}

class EmulatorThread {
 public:
  EmulatorThread(scip::ScipDeviceOptions options, scip::EmulatorLink link)
      : device_(options, scip::RoomScene(options.spec)), emulator_(&device_, std::move(link)) {
    opened_ = emulator_.Open();
    if (opened_.ok()) thread_ = std::thread([this] { (void)emulator_.Run(stop_, scip::WallSeconds() + 30.0); });
  }
  ~EmulatorThread() { Stop(); }
  /// Ends the emulator thread; device() may be read only after this (the thread appends to it).
  void Stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  const Status& opened() const { return opened_; }
  const scip::ScipDevice& device() const { return device_; }

 private:
  scip::ScipDevice device_;
  scip::ScipEmulator emulator_;
  Status opened_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

// Five scans through the client: the values the device recorded, stamps within 5 ms of the
// acquisition time despite the injected latency and jitter.
void ExpectFiveFaithfulScans(ByteStream* stream, EmulatorThread* emulator) {
  ASSERT_TRUE(stream->Open().ok());
  ScipClient client(stream, scip::WallSeconds);
  ScanRequest request;
  const Result<SessionInfo> session = client.Start(request);
  ASSERT_TRUE(session.ok()) << session.error();
  EXPECT_EQ(session.value().spec.amax, 725);
  EXPECT_EQ(session.value().version.at("PROT"), "SCIP 2.0");
  EXPECT_EQ(session.value().command.Beams(), 682);
  std::vector<ScanRead> reads;
  for (int i = 0; i < 5; ++i) {
    reads.push_back(client.ReadScan(1.0));
    ASSERT_EQ(reads.back().kind, ReadKind::kScan) << reads.back().problem;
  }
  client.Stop();
  emulator->Stop();
  double last = 0.0;
  for (const ScanRead& read : reads) {
    EXPECT_GT(read.stamp, last);
    last = read.stamp;
    const scip::ScanRecord* truth = nullptr;
    for (const scip::ScanRecord& r : emulator->device().records()) {
      if (r.timestamp_ms == read.frame.timestamp_ms) truth = &r;
    }
    ASSERT_NE(truth, nullptr);
    EXPECT_EQ(read.frame.ranges_mm, truth->ranges_mm);
    EXPECT_NEAR(read.stamp, truth->acquisition_time, 0.005);
  }
}

TEST(ScipClient, ReadsTheEmulatorOverAPseudoTerminal) {
  scip::ScipDeviceOptions options;
  options.latency = 0.02;
  options.jitter = 0.004;
  const std::string link = "/tmp/sar_slam_scip_client_test_" + std::to_string(::getpid());
  EmulatorThread emulator(options, {link, 0, 115200, ""});
  ASSERT_TRUE(emulator.opened().ok()) << emulator.opened().message();
  SerialStream serial(link, 115200);
  ExpectFiveFaithfulScans(&serial, &emulator);
}

TEST(ScipClient, ReadsTheEmulatorOverTcp) {
  scip::ScipDeviceOptions options;
  options.latency = 0.01;
  options.jitter = 0.002;
  const int port = 20000 + ::getpid() % 20000;
  EmulatorThread emulator(options, {"", port, 0, ""});
  ASSERT_TRUE(emulator.opened().ok()) << emulator.opened().message();
  TcpStream tcp("127.0.0.1", port);
  ExpectFiveFaithfulScans(&tcp, &emulator);
}

TEST(ScipClient, AWrongBaudRateIsNamed) {
  scip::ScipDeviceOptions options;
  const std::string link = "/tmp/sar_slam_scip_baud_test_" + std::to_string(::getpid());
  EmulatorThread emulator(options, {link, 0, 115200, ""});
  ASSERT_TRUE(emulator.opened().ok());
  SerialStream serial(link, 19200);
  ASSERT_TRUE(serial.Open().ok());
  ScipClient client(&serial, scip::WallSeconds);
  ScanRequest request;
  request.timeout = 0.3;
  const Result<SessionInfo> session = client.Start(request);
  ASSERT_FALSE(session.ok());
  EXPECT_NE(session.error().find("check the baud rate"), std::string::npos) << session.error();
}

TEST(ByteStreams, MissingPortsAndBadRatesSayWhatToFix) {
  SerialStream missing("/dev/sar_slam_no_such_port", 115200);
  const Status status = missing.Open();
  EXPECT_NE(status.message().find("cannot open serial port /dev/sar_slam_no_such_port: No such file or directory; "
                                  "check the port parameter"),
            std::string::npos)
      << status.message();
  EXPECT_NE(SerialStream("/dev/null", 115201).Open().message().find("115201 is not a standard serial rate"),
            std::string::npos);
  EXPECT_NE(SerialStream("/dev/null", 115200).Open().message().find("is not a serial port"), std::string::npos);
  EXPECT_NE(TcpStream("127.0.0.1", 70000).Open().message().find("not in 1..65535"), std::string::npos);
}

}  // namespace
}  // namespace sar_slam::core::drivers
