#include "sar_slam/core/drivers/scip_client.h"

#include <algorithm>

namespace sar_slam::core::drivers {

using scip::Response;
using scip::ScanCommand;

const char* ReadKindName(ReadKind kind) {
  switch (kind) {
    case ReadKind::kScan: return "scan";
    case ReadKind::kChecksum: return "checksum error";
    case ReadKind::kTruncated: return "truncated scan";
    case ReadKind::kMalformed: return "malformed frame";
    case ReadKind::kErrorStatus: return "error status";
    case ReadKind::kTimeout: return "timeout";
    case ReadKind::kDisconnected: return "disconnected";
  }
  return "unknown";
}

ScipClient::ScipClient(ByteStream* stream, std::function<double()> now) : stream_(stream), now_(std::move(now)) {}

Result<Response> ScipClient::Command(const std::string& line, double timeout) {
  const Status written = stream_->Write(line + "\n", timeout);
  if (!written.ok()) return written;
  const double deadline = now_() + timeout;
  while (true) {
    while (std::optional<std::string> framed = framer_.Next()) {
      Result<Response> response = scip::ParseResponse(*framed);
      // Anything else (scans still streaming from an earlier session, noise) is skipped.
      if (response.ok() && response.value().echo == line) return response;
    }
    const double left = deadline - now_();
    if (left <= 0.0) break;
    Result<std::string> bytes = stream_->Read(left);
    if (!bytes.ok()) return bytes.status();
    bytes_seen_ += bytes.value().size();
    framer_.Push(bytes.value());
  }
  if (bytes_seen_ == 0) {
    return Status::Error("no answer from " + stream_->Describe() + " to '" + line + "' within " +
                         std::to_string(timeout) + " s: check that it is a SCIP 2.0 Hokuyo, powered, on this port");
  }
  return Status::Error("no valid answer from " + stream_->Describe() + " to '" + line + "' in " +
                       std::to_string(bytes_seen_) + " bytes received: check the baud rate (baud parameter) "
                       "against the sensor's");
}

Result<SessionInfo> ScipClient::Start(const ScanRequest& request) {
  framer_.Clear();
  framer_.SetResyncPrefix("");
  clock_.Reset();
  bytes_seen_ = 0;
  // A sensor left scanning by an earlier session keeps streaming; QT stops it. In SCIP 1.1 mode
  // QT is unknown, so its answer is not required.
  (void)Command("QT", request.timeout);
  Result<Response> mode = Command("SCIP2.0", request.timeout);
  if (!mode.ok()) return mode.status();
  SessionInfo info;
  const auto info_command = [&](const std::string& line, std::map<std::string, std::string>* out) -> Status {
    Result<Response> r = Command(line, request.timeout);
    if (!r.ok()) return r.status();
    Result<std::map<std::string, std::string>> parsed = scip::ParseInfo(r.value());
    if (!parsed.ok()) return parsed.status();
    *out = parsed.value();
    return Status::Ok();
  };
  std::map<std::string, std::string> pp;
  for (const auto& [line, out] : {std::pair{"VV", &info.version}, std::pair{"PP", &pp}, std::pair{"II", &info.state}}) {
    const Status status = info_command(line, out);
    if (!status.ok()) return status;
  }
  Result<scip::SensorSpec> spec = scip::ParseSpec(pp);
  if (!spec.ok()) return Status::Error("the sensor's PP answer is unusable: " + spec.error());
  info.spec = spec.value();

  // Clock calibration: TM0 enters the adjustment mode, TM1 reads the clock, TM2 leaves.
  Result<Response> enter = Command("TM0", request.timeout);
  if (!enter.ok()) return enter.status();
  for (int i = 0; i < std::max(1, request.tm_samples); ++i) {
    const double sent = now_();
    Result<Response> r = Command("TM1", request.timeout);
    const double received = now_();
    if (!r.ok()) return r.status();
    Result<std::uint32_t> time = scip::ParseTime(r.value());
    if (time.ok()) clock_.AddSample(sent, received, time.value());
  }
  Result<Response> leave = Command("TM2", request.timeout);
  if (!leave.ok()) return leave.status();
  if (!clock_.calibrated()) return Status::Error("no TM1 answer carried a valid time: the sensor clock is unknown");
  info.best_round_trip = clock_.best_round_trip();

  ScanCommand& command = info.command;
  command.encoding = request.intensities ? scip::ScanEncoding::kRangeIntensity3 : scip::ScanEncoding::kRange3;
  command.start_step = request.start_step < 0 ? info.spec.amin : request.start_step;
  command.end_step = request.end_step < 0 ? info.spec.amax : request.end_step;
  command.cluster = request.cluster;
  command.count = 0;
  if (command.start_step < info.spec.amin || command.end_step > info.spec.amax || command.start_step > command.end_step) {
    return Status::Error("steps " + std::to_string(command.start_step) + ".." + std::to_string(command.end_step) +
                         " are outside the sensor's " + std::to_string(info.spec.amin) + ".." +
                         std::to_string(info.spec.amax) + " (PP AMIN..AMAX): fix start_step/end_step");
  }
  const std::string line = scip::FormatScanCommand(command);
  framer_.SetResyncPrefix(line.substr(0, 13));
  Result<Response> ack = Command(line, request.timeout);
  if (!ack.ok()) return ack.status();
  if (ack.value().status != "00") {
    return Status::Error("the sensor refused '" + line + "': " + scip::DescribeStatus(line, ack.value().status));
  }
  return info;
}

ScanRead ScipClient::Classify(const std::string& framed, double received) {
  ScanRead read;
  read.received = received;
  Result<Response> response = scip::ParseResponse(framed);
  if (!response.ok()) {
    read.kind = response.error().find("checksum") != std::string::npos ? ReadKind::kChecksum : ReadKind::kMalformed;
    read.problem = response.error();
    return read;
  }
  const Response& r = response.value();
  Result<ScanCommand> command = scip::ParseScanCommand(r.echo);
  if (!command.ok()) {
    read.kind = ReadKind::kMalformed;
    read.problem = "skipped a frame that is not a scan: '" + r.echo.substr(0, 40) + "'";
    return read;
  }
  if (r.status != "99") {
    read.kind = ReadKind::kErrorStatus;
    read.problem = "'" + r.echo + "' answered " + scip::DescribeStatus(r.echo, r.status);
    return read;
  }
  Result<scip::ScanFrame> frame = scip::ParseScan(r);
  if (frame.ok()) {
    read.kind = ReadKind::kScan;
    read.frame = std::move(frame).value();
    read.stamp = clock_.HostTime(read.frame.timestamp_ms);
    return read;
  }
  // Damaged: too few data characters means bytes were lost; otherwise a checksum failed.
  std::size_t characters = 0;
  for (std::size_t i = 1; i < r.lines.size(); ++i) characters += r.lines[i].empty() ? 0 : r.lines[i].size() - 1;
  const std::size_t width = command.value().encoding == scip::ScanEncoding::kRange2 ? 2 : 3;
  const std::size_t fields = command.value().encoding == scip::ScanEncoding::kRangeIntensity3 ? 2 : 1;
  const std::size_t expected = static_cast<std::size_t>(command.value().Beams()) * width * fields;
  read.kind = characters < expected ? ReadKind::kTruncated
              : frame.error().find("checksum") != std::string::npos ? ReadKind::kChecksum
                                                                   : ReadKind::kMalformed;
  read.problem = frame.error();
  return read;
}

ScanRead ScipClient::ReadScan(double timeout) {
  const double deadline = now_() + timeout;
  while (true) {
    while (std::optional<std::string> framed = framer_.Next()) {
      Result<Response> response = scip::ParseResponse(*framed);
      // The acknowledgement "MD...\n00P" of the running command carries no data.
      if (response.ok() && response.value().status == "00" && !response.value().echo.empty() &&
          response.value().echo[0] == 'M') {
        continue;
      }
      return Classify(*framed, now_());
    }
    const double left = deadline - now_();
    if (left <= 0.0) {
      ScanRead read;
      read.kind = ReadKind::kTimeout;
      read.problem = "no scan from " + stream_->Describe() + " within " + std::to_string(timeout) + " s";
      return read;
    }
    Result<std::string> bytes = stream_->Read(left);
    if (!bytes.ok()) {
      ScanRead read;
      read.kind = ReadKind::kDisconnected;
      read.problem = bytes.error();
      return read;
    }
    framer_.Push(bytes.value());
  }
}

void ScipClient::Stop() {
  if (!stream_->is_open()) return;
  (void)Command("QT", 0.3);
  (void)Command("RS", 0.3);
}

}  // namespace sar_slam::core::drivers
