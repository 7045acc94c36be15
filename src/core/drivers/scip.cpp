#include "sar_slam/core/drivers/scip.h"

#include <cmath>

namespace sar_slam::core::scip {
namespace {

constexpr unsigned char kEncodingOffset = 0x30;
constexpr unsigned char kMaxEncodedChar = 0x30 + 0x3F;

// A whole number made of ASCII digits only (no sign, no spaces), as SCIP writes its parameters.
std::optional<int> ParseDigits(std::string_view text) {
  if (text.empty() || text.size() > 9) return std::nullopt;
  int value = 0;
  for (char c : text) {
    if (c < '0' || c > '9') return std::nullopt;
    value = value * 10 + (c - '0');
  }
  return value;
}

std::string ZeroPadded(int value, int width) {
  std::string text = std::to_string(value);
  if (static_cast<int>(text.size()) < width) text.insert(0, static_cast<std::size_t>(width) - text.size(), '0');
  return text;
}

// A printable byte of a response line; anything else means line noise or a different protocol.
bool IsPrintable(char c) {
  const auto u = static_cast<unsigned char>(c);
  return u >= 0x20 && u < 0x7F;
}

}  // namespace

char Checksum(std::string_view data) {
  unsigned int sum = 0;
  for (char c : data) sum += static_cast<unsigned char>(c);
  return static_cast<char>((sum & 0x3Fu) + kEncodingOffset);
}

std::string WithChecksum(std::string_view data) {
  std::string line(data);
  line += Checksum(data);
  return line;
}

std::optional<std::uint32_t> Decode(std::string_view chars) {
  if (chars.empty() || chars.size() > 4) return std::nullopt;
  std::uint32_t value = 0;
  for (char c : chars) {
    const auto u = static_cast<unsigned char>(c);
    if (u < kEncodingOffset || u > kMaxEncodedChar) return std::nullopt;
    value = (value << 6) | static_cast<std::uint32_t>(u - kEncodingOffset);
  }
  return value;
}

std::optional<std::string> Encode(std::uint32_t value, int width) {
  if (width < 1 || width > 4) return std::nullopt;
  if (value >= (1u << (6 * width))) return std::nullopt;
  std::string chars(static_cast<std::size_t>(width), '0');
  for (int i = width - 1; i >= 0; --i) {
    chars[static_cast<std::size_t>(i)] = static_cast<char>((value & 0x3Fu) + kEncodingOffset);
    value >>= 6;
  }
  return chars;
}

// ---- framing ----------------------------------------------------------------------------------

ResponseFramer::ResponseFramer(std::size_t max_response_bytes)
    : max_response_bytes_(max_response_bytes < 4 ? 4 : max_response_bytes) {}

void ResponseFramer::Push(std::string_view bytes) {
  buffer_.append(bytes.data(), bytes.size());
  if (buffer_.size() <= max_response_bytes_) return;
  if (buffer_.find("\n\n") != std::string::npos) return;  // Next() will take it
  // No response can be this long: drop the oldest lines until it fits, so the newest, which may
  // start the next valid response, are kept and the framer resynchronises there.
  while (buffer_.size() > max_response_bytes_) {
    const std::size_t lf = buffer_.find('\n');
    const std::size_t drop = lf == std::string::npos ? buffer_.size() : lf + 1;
    discarded_bytes_ += drop;
    buffer_.erase(0, drop);
  }
}

std::optional<std::string> ResponseFramer::Next() {
  // Empty lines before a response (a stray LF, or the tail of a truncated one) are skipped.
  const std::size_t start = buffer_.find_first_not_of('\n');
  buffer_.erase(0, start == std::string::npos ? buffer_.size() : start);
  if (buffer_.empty()) return std::nullopt;
  const std::size_t end = buffer_.find("\n\n");
  const std::size_t resync = resync_prefix_.empty() ? std::string::npos : buffer_.find(resync_prefix_, 1);
  if (resync != std::string::npos && (end == std::string::npos || resync <= end)) {
    // A new scan begins before this response ended: what precedes it is a damaged response.
    std::string damaged = buffer_.substr(0, resync);
    if (damaged.back() != '\n') damaged += '\n';
    buffer_.erase(0, resync);
    return damaged;
  }
  if (end == std::string::npos) return std::nullopt;
  std::string response = buffer_.substr(0, end + 1);
  buffer_.erase(0, end + 2);
  return response;
}

Result<Response> ParseResponse(std::string_view framed) {
  std::vector<std::string_view> lines;
  std::size_t pos = 0;
  while (pos < framed.size()) {
    const std::size_t lf = framed.find('\n', pos);
    const std::size_t end = lf == std::string_view::npos ? framed.size() : lf;
    lines.push_back(framed.substr(pos, end - pos));
    pos = end + 1;
  }
  // A response handed over with its terminating empty line still attached.
  while (!lines.empty() && lines.back().empty() && lines.size() > 1) lines.pop_back();
  if (lines.empty() || lines.front().empty()) return Status::Error("empty response (no echoed command)");
  for (std::size_t i = 0; i < lines.size(); ++i) {
    for (char c : lines[i]) {
      if (!IsPrintable(c)) {
        return Status::Error("response line " + std::to_string(i + 1) + " holds the non-printable byte " +
                             std::to_string(static_cast<unsigned char>(c)));
      }
    }
  }
  if (lines.size() < 2) return Status::Error("response to '" + std::string(lines[0]) + "' has no status line");
  Response response;
  response.echo = std::string(lines[0]);
  const std::string_view status = lines[1];
  // In SCIP 1.1 mode the sensor answers "SCIP2.0" with a bare "0" (SCIP 1.1 has no checksum).
  if (status.size() == 1 && response.echo == "SCIP2.0") {
    response.status = std::string(status);
  } else if (status.size() == 3) {
    if (Checksum(status.substr(0, 2)) != status[2]) {
      return Status::Error("status line '" + std::string(status) + "' of '" + response.echo +
                           "' fails its checksum (expected '" + Checksum(status.substr(0, 2)) + "')");
    }
    response.status = std::string(status.substr(0, 2));
  } else {
    return Status::Error("status line of '" + response.echo + "' has " + std::to_string(status.size()) +
                         " characters, expected 3 (two status characters and a checksum)");
  }
  for (std::size_t i = 2; i < lines.size(); ++i) response.lines.emplace_back(lines[i]);
  return response;
}

Result<std::string> CheckLine(std::string_view line, const std::string& what) {
  if (line.size() < 2) return Status::Error(what + " is too short to hold data and a checksum");
  const std::string_view data = line.substr(0, line.size() - 1);
  const char expected = Checksum(data);
  if (line.back() != expected) {
    return Status::Error(what + " fails its checksum (got '" + std::string(1, line.back()) + "', expected '" +
                         std::string(1, expected) + "')");
  }
  return std::string(data);
}

std::string FormatResponse(std::string_view echo, std::string_view status,
                           const std::vector<std::string>& data_lines) {
  std::string text(echo);
  text += '\n';
  text += WithChecksum(status);
  text += '\n';
  for (const std::string& line : data_lines) {
    text += WithChecksum(line);
    text += '\n';
  }
  text += '\n';
  return text;
}

std::vector<std::string> SplitBlocks(std::string_view payload) {
  std::vector<std::string> blocks;
  for (std::size_t pos = 0; pos < payload.size(); pos += kMaxBlockLength) {
    blocks.emplace_back(payload.substr(pos, kMaxBlockLength));
  }
  return blocks;
}

// ---- information commands -------------------------------------------------------------------

Result<std::map<std::string, std::string>> ParseInfo(const Response& response) {
  if (response.status != "00") {
    return Status::Error("'" + response.echo + "' answered status '" + response.status + "', expected '00'");
  }
  std::map<std::string, std::string> info;
  for (std::size_t i = 0; i < response.lines.size(); ++i) {
    const std::string& line = response.lines[i];
    const std::string what = "'" + response.echo + "' line " + std::to_string(i + 1);
    // "KEY:VALUE;c": the checksum follows the ';' and covers what precedes it.
    if (line.size() < 3 || line[line.size() - 2] != ';') return Status::Error(what + " does not end in ';' and a checksum");
    const std::string body = line.substr(0, line.size() - 2);
    const char expected = Checksum(body);
    if (line.back() != expected) {
      return Status::Error(what + " ('" + body + "') fails its checksum (got '" + std::string(1, line.back()) +
                           "', expected '" + std::string(1, expected) + "')");
    }
    const std::size_t colon = body.find(':');
    if (colon == std::string::npos || colon == 0) return Status::Error(what + " ('" + body + "') is not KEY:VALUE");
    const std::string key = body.substr(0, colon);
    if (!info.emplace(key, body.substr(colon + 1)).second) return Status::Error(what + " repeats the key " + key);
  }
  return info;
}

double SensorSpec::StepAngle(double step) const { return (step - afrt) * 2.0 * M_PI / ares; }

Result<SensorSpec> ParseSpec(const std::map<std::string, std::string>& pp) {
  Status status;
  SensorSpec spec;
  const auto it = pp.find("MODL");
  if (it == pp.end()) {
    status.Add("PP is missing MODL");
  } else {
    spec.model = it->second;
  }
  const auto number = [&](const char* key, int* out) {
    const auto found = pp.find(key);
    if (found == pp.end()) {
      status.Add(std::string("PP is missing ") + key);
      return;
    }
    // SCAN is written "600" by SCIP 2.0 and "600rpm" by some firmwares; take the leading digits.
    std::string_view value = found->second;
    if (std::string_view(key) == "SCAN" && value.size() > 3 && value.substr(value.size() - 3) == "rpm") {
      value.remove_suffix(3);
    }
    const std::optional<int> parsed = ParseDigits(value);
    if (!parsed) {
      status.Add(std::string("PP ") + key + " is '" + found->second + "', not a whole number");
      return;
    }
    *out = *parsed;
  };
  number("DMIN", &spec.dmin_mm);
  number("DMAX", &spec.dmax_mm);
  number("ARES", &spec.ares);
  number("AMIN", &spec.amin);
  number("AMAX", &spec.amax);
  number("AFRT", &spec.afrt);
  number("SCAN", &spec.scan_rpm);
  if (!status.ok()) return status;
  if (spec.dmin_mm >= spec.dmax_mm) status.Add("PP gives DMIN >= DMAX");
  if (spec.ares <= 0) status.Add("PP gives ARES = 0 steps per revolution");
  if (spec.scan_rpm <= 0) status.Add("PP gives SCAN = 0 rpm");
  if (!(spec.amin <= spec.afrt && spec.afrt <= spec.amax)) status.Add("PP needs AMIN <= AFRT <= AMAX");
  if (spec.amax >= spec.ares) status.Add("PP gives AMAX beyond one revolution (ARES)");
  if (!status.ok()) return status;
  return spec;
}

std::vector<std::string> FormatSpec(const SensorSpec& spec) {
  return {"MODL:" + spec.model,
          "DMIN:" + std::to_string(spec.dmin_mm),
          "DMAX:" + std::to_string(spec.dmax_mm),
          "ARES:" + std::to_string(spec.ares),
          "AMIN:" + std::to_string(spec.amin),
          "AMAX:" + std::to_string(spec.amax),
          "AFRT:" + std::to_string(spec.afrt),
          "SCAN:" + std::to_string(spec.scan_rpm)};
}

// ---- time -------------------------------------------------------------------------------------

Result<std::uint32_t> ParseTime(const Response& response) {
  if (response.status != "00") {
    return Status::Error("'" + response.echo + "' answered status '" + response.status + "', expected '00'");
  }
  if (response.lines.size() != 1) {
    return Status::Error("'" + response.echo + "' returned " + std::to_string(response.lines.size()) +
                         " data lines, expected one time line");
  }
  Result<std::string> data = CheckLine(response.lines[0], "time line of '" + response.echo + "'");
  if (!data.ok()) return data.status();
  if (data.value().size() != 4) return Status::Error("time line of '" + response.echo + "' is not 4 characters");
  const std::optional<std::uint32_t> time = Decode(data.value());
  if (!time) return Status::Error("time line of '" + response.echo + "' holds a character outside 0x30..0x6F");
  return *time;
}

// ---- scans ------------------------------------------------------------------------------------

int ScanCommand::Beams() const {
  if (cluster <= 0 || end_step < start_step) return 0;
  return (end_step - start_step + 1 + cluster - 1) / cluster;
}

std::string FormatScanCommand(const ScanCommand& command) {
  const char letter = command.encoding == ScanEncoding::kRange3   ? 'D'
                      : command.encoding == ScanEncoding::kRange2 ? 'S'
                                                                  : 'E';
  std::string text = std::string("M") + letter + ZeroPadded(command.start_step, 4) + ZeroPadded(command.end_step, 4) +
                     ZeroPadded(command.cluster, 2) + ZeroPadded(command.interval, 1) + ZeroPadded(command.count, 2);
  if (!command.tag.empty()) text += ";" + command.tag;
  return text;
}

std::string ValidateScanCommand(const ScanCommand& command) {
  if (command.start_step < 0 || command.start_step > 9999) return "start step must be in 0..9999";
  if (command.end_step < 0 || command.end_step > 9999) return "end step must be in 0..9999";
  if (command.end_step < command.start_step) return "end step must not be below the start step";
  if (command.cluster < 1 || command.cluster > 99) return "cluster must be in 1..99";
  if (command.interval < 0 || command.interval > 9) return "scan interval must be in 0..9";
  if (command.count < 0 || command.count > 99) return "scan count must be in 0..99";
  if (command.tag.size() > 16) return "tag must be at most 16 characters";
  for (char c : command.tag) {
    if (!IsPrintable(c)) return "tag must be printable ASCII";
  }
  return "";
}

Result<ScanCommand> ParseScanCommand(std::string_view echo) {
  constexpr std::size_t kFixedLength = 15;  // "MD" + 4 + 4 + 2 + 1 + 2
  const std::string quoted = "'" + std::string(echo) + "'";
  if (echo.size() < kFixedLength) return Status::Error("scan echo " + quoted + " is shorter than 15 characters");
  ScanCommand command;
  if (echo[0] != 'M') return Status::Error("scan echo " + quoted + " is not an M command");
  switch (echo[1]) {
    case 'D': command.encoding = ScanEncoding::kRange3; break;
    case 'S': command.encoding = ScanEncoding::kRange2; break;
    case 'E': command.encoding = ScanEncoding::kRangeIntensity3; break;
    default: return Status::Error("scan echo " + quoted + " is not MD, MS or ME");
  }
  const std::optional<int> start = ParseDigits(echo.substr(2, 4));
  const std::optional<int> end = ParseDigits(echo.substr(6, 4));
  const std::optional<int> cluster = ParseDigits(echo.substr(10, 2));
  const std::optional<int> interval = ParseDigits(echo.substr(12, 1));
  const std::optional<int> count = ParseDigits(echo.substr(13, 2));
  if (!start || !end || !cluster || !interval || !count) {
    return Status::Error("scan echo " + quoted + " has a field that is not decimal digits");
  }
  command.start_step = *start;
  command.end_step = *end;
  command.cluster = *cluster;
  command.interval = *interval;
  command.count = *count;
  if (echo.size() > kFixedLength) {
    if (echo[kFixedLength] != ';') return Status::Error("scan echo " + quoted + " has extra characters without ';'");
    command.tag = std::string(echo.substr(kFixedLength + 1));
  }
  const std::string problem = ValidateScanCommand(command);
  if (!problem.empty()) return Status::Error("scan echo " + quoted + ": " + problem);
  return command;
}

Result<ScanFrame> ParseScan(const Response& response) {
  Result<ScanCommand> command = ParseScanCommand(response.echo);
  if (!command.ok()) return command.status();
  if (response.status != "99") {
    return Status::Error("scan '" + response.echo + "' carries status '" + response.status + "' (" +
                         DescribeStatus(response.echo, response.status) + "), not '99' (data)");
  }
  if (response.lines.empty()) return Status::Error("scan '" + response.echo + "' has no time line");
  ScanFrame frame;
  frame.command = command.value();
  Result<std::string> time = CheckLine(response.lines[0], "time line of scan '" + response.echo + "'");
  if (!time.ok()) return time.status();
  const std::optional<std::uint32_t> stamp = time.value().size() == 4 ? Decode(time.value()) : std::nullopt;
  if (!stamp) return Status::Error("time line of scan '" + response.echo + "' is not 4 encoded characters");
  frame.timestamp_ms = *stamp;

  std::string payload;
  for (std::size_t i = 1; i < response.lines.size(); ++i) {
    Result<std::string> block = CheckLine(response.lines[i], "data block " + std::to_string(i) + " of scan '" +
                                                                 response.echo + "'");
    if (!block.ok()) return block.status();
    // Only the last block may be shorter than 64 characters; a short block in the middle means
    // bytes were lost that happened to leave a valid checksum.
    if (block.value().size() > kMaxBlockLength ||
        (i + 1 < response.lines.size() && block.value().size() != kMaxBlockLength)) {
      return Status::Error("data block " + std::to_string(i) + " of scan '" + response.echo + "' has " +
                           std::to_string(block.value().size()) + " characters, expected 64");
    }
    payload += block.value();
  }
  const bool with_intensity = frame.command.encoding == ScanEncoding::kRangeIntensity3;
  const std::size_t width = frame.command.encoding == ScanEncoding::kRange2 ? 2 : 3;
  const std::size_t beams = static_cast<std::size_t>(frame.command.Beams());
  const std::size_t expected = beams * width * (with_intensity ? 2 : 1);
  if (payload.size() != expected) {
    return Status::Error("scan '" + response.echo + "' holds " + std::to_string(payload.size()) +
                         " data characters, expected " + std::to_string(expected) + " for " +
                         std::to_string(beams) + " beams");
  }
  frame.ranges_mm.reserve(beams);
  if (with_intensity) frame.intensities.reserve(beams);
  std::size_t pos = 0;
  for (std::size_t beam = 0; beam < beams; ++beam) {
    for (int field = 0; field < (with_intensity ? 2 : 1); ++field) {
      const std::optional<std::uint32_t> value = Decode(std::string_view(payload).substr(pos, width));
      if (!value) {
        return Status::Error("scan '" + response.echo + "' beam " + std::to_string(beam) +
                             " holds a character outside 0x30..0x6F");
      }
      (field == 0 ? frame.ranges_mm : frame.intensities).push_back(*value);
      pos += width;
    }
  }
  return frame;
}

Result<std::vector<std::string>> FormatScanLines(const ScanCommand& command, std::uint32_t timestamp_ms,
                                                 const std::vector<std::uint32_t>& ranges_mm,
                                                 const std::vector<std::uint32_t>& intensities) {
  const bool with_intensity = command.encoding == ScanEncoding::kRangeIntensity3;
  const int width = command.encoding == ScanEncoding::kRange2 ? 2 : 3;
  const std::size_t beams = static_cast<std::size_t>(command.Beams());
  if (ranges_mm.size() != beams) {
    return Status::Error(std::to_string(ranges_mm.size()) + " ranges given for a command of " +
                         std::to_string(beams) + " beams");
  }
  if (with_intensity && intensities.size() != beams) {
    return Status::Error(std::to_string(intensities.size()) + " intensities given for an ME command of " +
                         std::to_string(beams) + " beams");
  }
  const std::optional<std::string> stamp = Encode(timestamp_ms % kTimestampModulus, 4);
  std::string payload;
  payload.reserve(beams * static_cast<std::size_t>(width) * 2);
  for (std::size_t beam = 0; beam < beams; ++beam) {
    const std::optional<std::string> range = Encode(ranges_mm[beam], width);
    if (!range) return Status::Error("range " + std::to_string(ranges_mm[beam]) + " does not fit the encoding");
    payload += *range;
    if (with_intensity) {
      const std::optional<std::string> intensity = Encode(intensities[beam], width);
      if (!intensity) return Status::Error("intensity " + std::to_string(intensities[beam]) + " does not fit");
      payload += *intensity;
    }
  }
  std::vector<std::string> lines{*stamp};
  for (std::string& block : SplitBlocks(payload)) lines.push_back(std::move(block));
  return lines;
}

std::string DescribeStatus(std::string_view command, std::string_view status) {
  if (status == "00") return "ok";
  if (status == "99" && !command.empty() && command[0] == 'M') return "scan data follows";
  if (command.rfind("SCIP2.0", 0) == 0) return "answered by a sensor already in SCIP 2.0 mode";
  if (!command.empty() && command[0] == 'M') {
    static const std::map<std::string, std::string, std::less<>> kScanErrors = {
        {"01", "start step is not a number"},   {"02", "end step is not a number"},
        {"03", "cluster count is not a number"}, {"04", "end step is out of range"},
        {"05", "end step is below the start step"}, {"06", "scan interval is not a number"},
        {"07", "number of scans is not a number"}};
    const auto it = kScanErrors.find(status);
    if (it != kScanErrors.end()) return it->second;
  }
  return "error status '" + std::string(status) + "'";
}

}  // namespace sar_slam::core::scip
