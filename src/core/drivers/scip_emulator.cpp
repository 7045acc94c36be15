#include "sar_slam/core/drivers/scip_emulator.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <pty.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <ctime>
#include <sstream>

namespace sar_slam::core::scip {
namespace {

int BaudOf(speed_t speed) {
  switch (speed) {
    case B9600: return 9600;
    case B19200: return 19200;
    case B38400: return 38400;
    case B57600: return 57600;
    case B115200: return 115200;
    case B230400: return 230400;
    case B460800: return 460800;
    case B500000: return 500000;
    case B921600: return 921600;
    default: return -1;
  }
}

void WriteAll(int fd, const std::string& bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
    } else if (n < 0 && errno == EAGAIN) {
      pollfd p{fd, POLLOUT, 0};
      if (::poll(&p, 1, 100) <= 0) return;  // nobody reads: what a real line would lose is lost
    } else {
      return;
    }
  }
}

}  // namespace

double WallSeconds() {
  timespec t{};
  ::clock_gettime(CLOCK_REALTIME, &t);
  return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_nsec) * 1e-9;
}

ScipEmulator::ScipEmulator(ScipDevice* device, EmulatorLink link) : device_(device), link_(std::move(link)) {}

ScipEmulator::~ScipEmulator() {
  CloseTransport();
  if (log_ != nullptr) std::fclose(log_);
}

Status ScipEmulator::Open() {
  if (link_.pty_link.empty() == (link_.tcp_port == 0)) return Status::Error("give exactly one of a pty link and a TCP port");
  if (!link_.truth_log.empty()) {
    log_ = std::fopen(link_.truth_log.c_str(), "w");
    if (log_ == nullptr) return Status::Error("cannot write the truth log " + link_.truth_log + ": " + std::strerror(errno));
  }
  return OpenTransport();
}

Status ScipEmulator::OpenTransport() {
  if (!link_.pty_link.empty()) {
    char name[256] = {};
    if (::openpty(&master_, &slave_, name, nullptr, nullptr) != 0) return Status::Error(std::string("openpty failed: ") + std::strerror(errno));
    termios tio{};
    ::tcgetattr(slave_, &tio);
    ::cfmakeraw(&tio);  // until the host configures the port, nothing is echoed or translated
    ::tcsetattr(slave_, TCSANOW, &tio);
    ::fcntl(master_, F_SETFL, ::fcntl(master_, F_GETFL) | O_NONBLOCK);
    slave_name_ = name;
    ::unlink(link_.pty_link.c_str());
    if (::symlink(name, link_.pty_link.c_str()) != 0) {
      return Status::Error("cannot link " + link_.pty_link + " to " + name + ": " + std::strerror(errno));
    }
    return Status::Ok();
  }
  listen_ = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  const int one = 1;
  ::setsockopt(listen_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof(one));
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<std::uint16_t>(link_.tcp_port));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);  // loopback only: an emulator is no network service
  if (::bind(listen_, reinterpret_cast<sockaddr*>(&address), sizeof(address)) != 0 || ::listen(listen_, 1) != 0) {
    const int error = errno;
    ::close(listen_);
    listen_ = -1;
    return Status::Error("cannot listen on 127.0.0.1:" + std::to_string(link_.tcp_port) + ": " + std::strerror(error));
  }
  return Status::Ok();
}

void ScipEmulator::CloseTransport() {
  for (int* fd : {&client_, &listen_, &master_, &slave_}) {
    if (*fd >= 0) ::close(*fd);
    *fd = -1;
  }
  if (!link_.pty_link.empty()) ::unlink(link_.pty_link.c_str());
  slave_name_.clear();
}

void ScipEmulator::Log(const std::string& line) {
  if (log_ == nullptr) return;
  std::fputs(line.c_str(), log_);
  std::fputc('\n', log_);
  std::fflush(log_);  // a test reads the log while the emulator runs
}

void ScipEmulator::LogNewRecords() {
  const std::vector<ScanRecord>& records = device_->records();
  for (; logged_records_ < records.size(); ++logged_records_) {
    const ScanRecord& r = records[logged_records_];
    std::ostringstream line;
    line.precision(6);
    line << std::fixed << "scan," << r.index << "," << r.acquisition_time << "," << r.timestamp_ms << ","
         << FaultName(r.fault) << ",";
    for (std::size_t i = 0; i < r.ranges_mm.size(); ++i) line << (i ? " " : "") << r.ranges_mm[i];
    Log(line.str());
  }
}

void ScipEmulator::Serve(double now) {
  const int io = link_.pty_link.empty() ? client_ : master_;
  if (io < 0) return;
  char buffer[1024];
  const ssize_t n = ::read(io, buffer, sizeof(buffer));
  bool wrong_baud = false;
  if (!link_.pty_link.empty() && link_.baud > 0) {
    termios tio{};
    wrong_baud = ::tcgetattr(slave_, &tio) == 0 && BaudOf(::cfgetospeed(&tio)) != link_.baud;
  }
  if (n > 0) {
    if (wrong_baud) {
      // At the wrong rate every byte arrives as a different one, in both directions.
      WriteAll(io, std::string(static_cast<std::size_t>(n), '\xF8'));
    } else {
      device_->Receive(std::string_view(buffer, static_cast<std::size_t>(n)), now);
    }
  } else if (n == 0 && io == client_) {
    ::close(client_);  // the host disconnected; wait for the next one
    client_ = -1;
  }
}

Status ScipEmulator::Run(const std::atomic<bool>& stop, double until) {
  while (!stop && WallSeconds() < until) {
    double now = WallSeconds();
    if (!device_->plugged_in()) {
      if (now < device_->replug_time()) {
        ::usleep(static_cast<useconds_t>(std::min(0.01, device_->replug_time() - now) * 1e6));
        continue;
      }
      device_->Replug();
      const Status opened = OpenTransport();
      if (!opened.ok()) return opened;
      std::ostringstream line;
      line.precision(6);
      line << std::fixed << "replug," << WallSeconds();
      Log(line.str());
      continue;
    }
    if (listen_ >= 0) {
      const int accepted = ::accept4(listen_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
      if (accepted >= 0) {
        if (client_ >= 0) ::close(client_);  // a Hokuyo serves one host at a time
        client_ = accepted;
      }
    }
    const int io = link_.pty_link.empty() ? client_ : master_;
    const double wait = std::clamp(device_->NextEventTime() - now, 0.0, 0.005);
    std::vector<pollfd> fds;
    if (io >= 0) fds.push_back({io, POLLIN, 0});
    if (listen_ >= 0) fds.push_back({listen_, POLLIN, 0});
    ::poll(fds.data(), fds.size(), static_cast<int>(std::ceil(wait * 1000.0)));
    now = WallSeconds();
    Serve(now);
    std::string out;
    const bool plugged = device_->Step(now, &out);
    const int target = link_.pty_link.empty() ? client_ : master_;
    if (!out.empty() && target >= 0) WriteAll(target, out);
    LogNewRecords();
    if (!plugged) {
      std::ostringstream line;
      line.precision(6);
      line << std::fixed << "unplug," << now;
      Log(line.str());
      CloseTransport();
    }
  }
  LogNewRecords();
  return Status::Ok();
}

}  // namespace sar_slam::core::scip
