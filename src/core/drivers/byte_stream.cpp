#include "sar_slam/core/drivers/byte_stream.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <utility>

namespace sar_slam::core::drivers {
namespace {

std::string ErrnoText(int error) { return std::strerror(error); }

int TimeoutMs(double seconds) { return seconds <= 0.0 ? 0 : static_cast<int>(std::ceil(seconds * 1000.0)); }

speed_t SpeedConstant(int baud) {
  switch (baud) {
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    case 460800: return B460800;
    case 500000: return B500000;
    case 921600: return B921600;
    default: return B0;
  }
}

}  // namespace

ByteStream::~ByteStream() { Close(); }

void ByteStream::Close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

Result<std::string> ByteStream::Read(double timeout) {
  if (fd_ < 0) return Status::Error(Describe() + " is not open");
  pollfd p{fd_, POLLIN, 0};
  const int ready = ::poll(&p, 1, TimeoutMs(timeout));
  if (ready < 0) {
    if (errno == EINTR) return std::string();
    return Status::Error(Describe() + ": poll failed: " + ErrnoText(errno));
  }
  if (ready == 0) return std::string();
  if ((p.revents & (POLLERR | POLLNVAL)) != 0) return Status::Error(Describe() + ": the device reported an error");
  char buffer[4096];
  const ssize_t n = ::read(fd_, buffer, sizeof(buffer));
  if (n > 0) return std::string(buffer, static_cast<std::size_t>(n));
  if (n == 0) return Status::Error(Describe() + ": end of stream (the device went away)");
  if (errno == EAGAIN || errno == EINTR) return std::string();
  return Status::Error(Describe() + ": read failed: " + ErrnoText(errno));
}

Status ByteStream::Write(std::string_view bytes, double timeout) {
  if (fd_ < 0) return Status::Error(Describe() + " is not open");
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout);
  while (!bytes.empty()) {
    const ssize_t n = ::write(fd_, bytes.data(), bytes.size());
    if (n > 0) {
      bytes.remove_prefix(static_cast<std::size_t>(n));
      continue;
    }
    if (n < 0 && errno != EAGAIN && errno != EINTR) return Status::Error(Describe() + ": write failed: " + ErrnoText(errno));
    const double left = std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
    if (left <= 0.0) return Status::Error(Describe() + ": write timed out");
    pollfd p{fd_, POLLOUT, 0};
    ::poll(&p, 1, TimeoutMs(left));
  }
  return Status::Ok();
}

const std::vector<int>& SerialStream::SupportedBauds() {
  static const std::vector<int> bauds = {9600, 19200, 38400, 57600, 115200, 230400, 460800, 500000, 921600};
  return bauds;
}

std::string SerialStream::Describe() const { return "serial " + path_ + " at " + std::to_string(baud_) + " baud"; }

Status SerialStream::Open() {
  Close();
  const speed_t speed = SpeedConstant(baud_);
  if (speed == B0) {
    std::string list;
    for (int b : SupportedBauds()) list += (list.empty() ? "" : ", ") + std::to_string(b);
    return Status::Error("baud rate " + std::to_string(baud_) + " is not a standard serial rate; use one of " + list +
                         " (the URG-04LX: 19200 on RS-232 by default, any value over USB)");
  }
  const int fd = ::open(path_.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
  if (fd < 0) {
    const int error = errno;
    std::string hint = error == ENOENT   ? "check the port parameter and that the sensor is plugged in (ls /dev/ttyACM*)"
                       : error == EACCES ? "add the user to the dialout group or fix the device's permissions"
                                         : "check the port parameter";
    return Status::Error("cannot open serial port " + path_ + ": " + ErrnoText(error) + "; " + hint);
  }
  termios tio{};
  if (::tcgetattr(fd, &tio) != 0) {
    const int error = errno;
    ::close(fd);
    return Status::Error(path_ + " is not a serial port (" + ErrnoText(error) + "); check the port parameter");
  }
  ::cfmakeraw(&tio);
  tio.c_cflag |= CLOCAL | CREAD;
  tio.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | CRTSCTS);
  tio.c_cc[VMIN] = 0;  // reads return what is there; poll(2) does the waiting
  tio.c_cc[VTIME] = 0;
  ::cfsetispeed(&tio, speed);
  ::cfsetospeed(&tio, speed);
  if (::tcsetattr(fd, TCSANOW, &tio) != 0) {
    const int error = errno;
    ::close(fd);
    return Status::Error("cannot configure " + path_ + " at " + std::to_string(baud_) + " baud: " + ErrnoText(error));
  }
  ::tcflush(fd, TCIOFLUSH);  // bytes of an earlier session would desynchronise the first answer
  fd_ = fd;
  return Status::Ok();
}

std::string TcpStream::Describe() const { return "tcp " + host_ + ":" + std::to_string(port_); }

Status TcpStream::Open() {
  Close();
  if (port_ <= 0 || port_ > 65535) return Status::Error("TCP port " + std::to_string(port_) + " is not in 1..65535");
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* found = nullptr;
  const int lookup = ::getaddrinfo(host_.c_str(), std::to_string(port_).c_str(), &hints, &found);
  if (lookup != 0 || found == nullptr) {
    return Status::Error("cannot resolve host '" + host_ + "': " + ::gai_strerror(lookup) + "; check the host parameter");
  }
  const int fd = ::socket(found->ai_family, found->ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC, found->ai_protocol);
  if (fd < 0) {
    ::freeaddrinfo(found);
    return Status::Error("cannot create a socket: " + ErrnoText(errno));
  }
  int result = ::connect(fd, found->ai_addr, found->ai_addrlen);
  ::freeaddrinfo(found);
  if (result != 0 && errno == EINPROGRESS) {
    pollfd p{fd, POLLOUT, 0};
    result = ::poll(&p, 1, TimeoutMs(connect_timeout_)) == 1 ? 0 : -1;
    int error = ETIMEDOUT;
    if (result == 0) {
      socklen_t length = sizeof(error);
      ::getsockopt(fd, SOL_SOCKET, SO_ERROR, &error, &length);
      if (error != 0) result = -1;
    }
    errno = error;
  }
  if (result != 0) {
    const int error = errno;
    ::close(fd);
    return Status::Error("cannot connect to " + host_ + ":" + std::to_string(port_) + ": " + ErrnoText(error) +
                         "; check the host and tcp_port parameters and that the sensor is powered");
  }
  const int one = 1;
  ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof(one));  // commands are tiny; don't batch them
  fd_ = fd;
  return Status::Ok();
}

}  // namespace sar_slam::core::drivers
