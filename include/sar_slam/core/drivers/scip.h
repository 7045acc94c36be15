// SCIP 2.0, the command protocol of Hokuyo laser range finders (URG-04LX over USB serial, the
// Ethernet models over TCP), written from Hokuyo's "Communication Protocol Specification For
// SCIP2.0 Standard" (URG Series, doc. C-42-03320B).
//
// The protocol is line based. A command is one line ("MD0044072501000\n"). Every response starts
// with the command echoed, then a status line of two characters and their checksum ("00P"), then
// zero or more data lines, and ends with an empty line (two consecutive LFs). Each data line is a
// block of at most 64 characters followed by one checksum character: the sum of the block's bytes,
// lower 6 bits, plus 0x30 (spec section 2.3). Numbers are written in 2-, 3- or 4-character
// encodings: each character carries 6 bits, offset by 0x30, most significant first.
//
// Nothing here throws on data: every malformed response comes back as a Status naming the problem,
// so a driver can count it, drop the damaged scan and carry on.
#pragma once

#include "sar_slam/core/common/status.h"

#include <cstddef>
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace sar_slam::core::scip {

/// Characters per data line before its checksum (spec 2.3).
constexpr std::size_t kMaxBlockLength = 64;

// ---- characters -----------------------------------------------------------------------------

/// The checksum character of `data`: (sum of its bytes & 0x3F) + 0x30.
char Checksum(std::string_view data);

/// `data` followed by its checksum character.
std::string WithChecksum(std::string_view data);

/// Decodes a 1- to 4-character SCIP number (each character c carries c - 0x30 in 6 bits).
/// @return the value, or nullopt when `chars` is empty, longer than 4, or holds a character
///         outside 0x30..0x6F.
std::optional<std::uint32_t> Decode(std::string_view chars);

/// Encodes `value` in `width` characters (1..4).
/// @return the characters, or nullopt when width is out of 1..4 or value needs more than 6*width bits.
std::optional<std::string> Encode(std::uint32_t value, int width);

// ---- framing ----------------------------------------------------------------------------------

/// Splits a byte stream into responses (everything up to an empty line). Bytes arrive in any
/// chunking. A stream that grows past `max_response_bytes` without an empty line is cut at its last
/// LF and the bytes before it discarded (counted), so a device spewing noise cannot exhaust memory.
///
/// With a resync prefix set (the first 13 characters of the running scan command, "MD00440725010":
/// all of it but the count of scans still to come), a response also ends where that prefix appears again: a scan truncated on the wire, or garbage
/// in front of a scan, then comes out as one damaged response of its own instead of swallowing the
/// good scan that follows it.
class ResponseFramer {
 public:
  /// @param max_response_bytes  the longest response accepted; the default holds an ME scan of
  ///        the URG-04LX's 769 steps (2 x 3 x 769 chars in 73 blocks) with room to spare.
  explicit ResponseFramer(std::size_t max_response_bytes = 16384);

  /// Appends received bytes.
  void Push(std::string_view bytes);
  /// The next complete response without its terminating empty line (lines joined by '\n', the
  /// last one ending with '\n'), or nullopt when none is complete yet.
  std::optional<std::string> Next();
  /// Drops everything buffered (after a reconnect).
  void Clear() { buffer_.clear(); }
  /// Sets (or, with "", clears) the prefix that starts a new response wherever it appears.
  void SetResyncPrefix(std::string prefix) { resync_prefix_ = std::move(prefix); }

  std::size_t buffered_bytes() const { return buffer_.size(); }
  /// Bytes thrown away because no response ended within max_response_bytes.
  std::size_t discarded_bytes() const { return discarded_bytes_; }

 private:
  std::size_t max_response_bytes_;
  std::string buffer_;
  std::string resync_prefix_;
  std::size_t discarded_bytes_ = 0;
};

/// One response split into its parts. Data lines keep their checksum character.
struct Response {
  std::string echo;                 ///< the command line as echoed, without LF
  std::string status;               ///< "00", "99", ... ("0" for SCIP2.0 answered in SCIP 1.1)
  std::vector<std::string> lines;   ///< the data lines, each still ending in its checksum character
};

/// Splits a framed response (from ResponseFramer::Next) into echo, status and data lines and
/// checks the status line's checksum. The echo is not validated here (see ParseScanCommand).
/// @return the response, or the problem: empty text, a missing status line, a status line of the
///         wrong length, a failed status checksum, a control or non-ASCII byte.
Result<Response> ParseResponse(std::string_view framed);

/// Checks a data line's checksum and returns the line without it.
/// @param what  names the line in the error ("scan block 3").
Result<std::string> CheckLine(std::string_view line, const std::string& what);

/// Builds a response's bytes: the echo, the status with its checksum, each data line with its
/// checksum, and the terminating empty line. Used by the emulator and by tests.
std::string FormatResponse(std::string_view echo, std::string_view status,
                           const std::vector<std::string>& data_lines);

/// Splits a payload into blocks of at most kMaxBlockLength characters (the last may be shorter).
std::vector<std::string> SplitBlocks(std::string_view payload);

// ---- information commands (VV, PP, II) ------------------------------------------------------

/// Parses "KEY:VALUE;c" lines into a map; c is the checksum of "KEY:VALUE" (the ';' is not
/// summed, spec 2.3 and its PP example "DMIN:20;4").
/// @return the map, or the first problem: a status other than "00", a line without ':' or ';',
///         a failed checksum, a key given twice.
Result<std::map<std::string, std::string>> ParseInfo(const Response& response);

/// What PP tells about the sensor.
struct SensorSpec {
  std::string model;     ///< MODL
  int dmin_mm = 0;       ///< DMIN: shortest range measured
  int dmax_mm = 0;       ///< DMAX: longest range measured
  int ares = 0;          ///< ARES: steps per full revolution
  int amin = 0;          ///< AMIN: first measurable step
  int amax = 0;          ///< AMAX: last measurable step
  int afrt = 0;          ///< AFRT: the step pointing straight ahead
  int scan_rpm = 0;      ///< SCAN: motor speed, revolutions per minute

  /// The angle of `step`, radians, counter-clockwise from straight ahead.
  double StepAngle(double step) const;
  /// Seconds per revolution (60 / scan_rpm).
  double ScanPeriod() const { return 60.0 / scan_rpm; }
  /// Seconds between two adjacent steps.
  double StepTime() const { return ScanPeriod() / ares; }
};

/// Reads the PP keys MODL, DMIN, DMAX, ARES, AMIN, AMAX, AFRT, SCAN.
/// @return the spec, or every problem: a missing key, a value that is not a whole number, a range
///         that cannot be (dmin >= dmax, amin > afrt > amax, ares or scan_rpm not positive).
Result<SensorSpec> ParseSpec(const std::map<std::string, std::string>& pp);

/// The PP lines ("KEY:VALUE", without checksums) describing `spec`, in the spec's order.
std::vector<std::string> FormatSpec(const SensorSpec& spec);

// ---- time (TM) --------------------------------------------------------------------------------

/// The sensor's clock counts milliseconds in 24 bits and wraps after 2^24 ms (about 4.66 h).
constexpr std::uint32_t kTimestampModulus = 1u << 24;

/// Parses a TM1 response: status "00" and one 4-character time line.
/// @return the sensor time in ms, or the problem.
Result<std::uint32_t> ParseTime(const Response& response);

// ---- scans (MD, MS, ME) -------------------------------------------------------------------------

/// The data a scan command asks for.
enum class ScanEncoding {
  kRange3,           ///< MD: ranges, 3 characters each
  kRange2,           ///< MS: ranges, 2 characters each (values above 4095 mm saturate)
  kRangeIntensity3,  ///< ME: range and intensity per step, 3 characters each
};

/// A scan command: "M" + D/S/E + start(4) + end(4) + cluster(2) + interval(1) + count(2) [+ ";tag"].
struct ScanCommand {
  ScanEncoding encoding = ScanEncoding::kRange3;
  int start_step = 0;
  int end_step = 0;
  int cluster = 1;        ///< adjacent steps merged into one value (1..99)
  int interval = 0;       ///< scans skipped between two sent (0..9)
  int count = 0;          ///< scans to send; 0 = until QT. In each scan's echo: the scans still to come.
  std::string tag;        ///< optional string the sensor echoes back (";tag"), up to 16 characters

  /// Values per scan: ceil((end - start + 1) / cluster).
  int Beams() const;
};

/// The command line (without LF); throws nothing, but ValidateScanCommand should pass first.
std::string FormatScanCommand(const ScanCommand& command);
/// "" when the command's fields are in the encodable ranges and start <= end, else the problem.
std::string ValidateScanCommand(const ScanCommand& command);
/// Parses an echoed scan command.
/// @return the command, or the problem: wrong length, not M[DSE], a field that is not digits.
Result<ScanCommand> ParseScanCommand(std::string_view echo);

/// One decoded scan.
struct ScanFrame {
  ScanCommand command;                  ///< from the echo: steps, cluster, scans remaining
  std::uint32_t timestamp_ms = 0;       ///< sensor clock at the scan, 24 bits
  std::vector<std::uint32_t> ranges_mm; ///< one per beam; values below DMIN are error codes
  std::vector<std::uint32_t> intensities;  ///< ME only, one per beam
};

/// Decodes a scan response with status "99" (data follows). Every block's checksum is checked and
/// the number of values must be exactly command.Beams().
/// @return the scan, or the first problem (names the block whose checksum failed).
Result<ScanFrame> ParseScan(const Response& response);

/// The data lines (without checksums) of a scan: the timestamp and the encoded values in blocks.
/// @return the lines, or the problem: a value count that does not match the command, a value
///         that does not fit its encoding.
Result<std::vector<std::string>> FormatScanLines(const ScanCommand& command, std::uint32_t timestamp_ms,
                                                 const std::vector<std::uint32_t>& ranges_mm,
                                                 const std::vector<std::uint32_t>& intensities);

/// Meaning of a status for a command, for log messages ("00" -> "ok"; "0E" after SCIP2.0 ->
/// "already in SCIP 2.0"; scan errors "01".."0F" name the bad field).
std::string DescribeStatus(std::string_view command, std::string_view status);

}  // namespace sar_slam::core::scip
