// Byte transports of the laser driver: a serial port (termios, raw mode) and a TCP connection.
// Both are non-blocking file descriptors waited on with poll(2), so a read or write never blocks
// longer than the timeout it is given, and a vanished device comes back as an error, not a hang.
#pragma once

#include "sar_slam/core/common/status.h"

#include <string>
#include <string_view>
#include <vector>

namespace sar_slam::core::drivers {

class ByteStream {
 public:
  virtual ~ByteStream();
  ByteStream() = default;
  ByteStream(const ByteStream&) = delete;
  ByteStream& operator=(const ByteStream&) = delete;

  /// Opens the device. @return ok, or what went wrong and what to check (a missing port, a
  ///         refused connection, a permission problem).
  virtual Status Open() = 0;
  /// Closes it; closing a closed stream does nothing.
  void Close();
  bool is_open() const { return fd_ >= 0; }
  /// Waits up to `timeout` s for bytes and returns what arrived ("" on timeout).
  /// @return the bytes, or an error when the device is gone (hang-up, EOF, I/O error).
  Result<std::string> Read(double timeout);
  /// Writes all of `bytes` within `timeout` s. @return ok, or the problem.
  Status Write(std::string_view bytes, double timeout);
  /// "serial /dev/ttyACM0 at 115200 baud", "tcp 192.168.0.10:10940".
  virtual std::string Describe() const = 0;

 protected:
  int fd_ = -1;
};

/// A serial port in raw mode (no echo, no line editing, no translation of CR/LF, 8N1, no flow
/// control): SCIP is binary-safe ASCII and any translation would corrupt checksums.
class SerialStream : public ByteStream {
 public:
  /// @param baud  one of SupportedBauds(); checked by Open.
  SerialStream(std::string path, int baud) : path_(std::move(path)), baud_(baud) {}
  Status Open() override;
  std::string Describe() const override;

  /// The standard rates a termios port accepts; the URG-04LX's RS-232 side speaks 19200 (its
  /// default), 57600 or 115200, and ignores the rate over USB.
  static const std::vector<int>& SupportedBauds();

 private:
  std::string path_;
  int baud_;
};

/// A TCP client connection (Ethernet Hokuyos listen on port 10940).
class TcpStream : public ByteStream {
 public:
  TcpStream(std::string host, int port, double connect_timeout = 2.0)
      : host_(std::move(host)), port_(port), connect_timeout_(connect_timeout) {}
  Status Open() override;
  std::string Describe() const override;

 private:
  std::string host_;
  int port_;
  double connect_timeout_;
};

}  // namespace sar_slam::core::drivers
