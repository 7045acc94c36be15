#include "sar_slam/core/drivers/scip_fuzz.h"

#include "sar_slam/core/drivers/scip.h"

#include <algorithm>
#include <random>
#include <vector>

namespace sar_slam::core::scip {
namespace {

// The framer's bound in the fuzz run: small enough that noise regularly overflows it.
constexpr std::size_t kFuzzMaxResponse = 4096;

struct Input {
  std::string bytes;
  bool pristine = false;
  bool is_scan = false;
  bool noise = false;
  ScanCommand command;
  std::uint32_t timestamp = 0;
  std::vector<std::uint32_t> ranges;
  std::vector<std::uint32_t> intensities;
};

int Uniform(std::mt19937_64& rng, int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); }

Input MakeScan(std::mt19937_64& rng) {
  Input input;
  input.is_scan = true;
  ScanCommand& command = input.command;
  const int kind = Uniform(rng, 0, 2);
  command.encoding = kind == 0 ? ScanEncoding::kRange3 : kind == 1 ? ScanEncoding::kRange2 : ScanEncoding::kRangeIntensity3;
  command.start_step = Uniform(rng, 0, 400);
  command.end_step = Uniform(rng, command.start_step, 768);
  command.cluster = Uniform(rng, 1, 4);
  command.count = Uniform(rng, 0, 99);
  if (Uniform(rng, 0, 9) == 0) command.tag = "t" + std::to_string(Uniform(rng, 0, 999));
  const std::uint32_t max_value = command.encoding == ScanEncoding::kRange2 ? 4095u : (1u << 18) - 1;
  for (int i = 0; i < command.Beams(); ++i) {
    input.ranges.push_back(static_cast<std::uint32_t>(Uniform(rng, 0, static_cast<int>(max_value))));
    if (command.encoding == ScanEncoding::kRangeIntensity3) {
      input.intensities.push_back(static_cast<std::uint32_t>(Uniform(rng, 0, static_cast<int>(max_value))));
    }
  }
  input.timestamp = static_cast<std::uint32_t>(Uniform(rng, 0, static_cast<int>(kTimestampModulus - 1)));
  const Result<std::vector<std::string>> lines =
      FormatScanLines(command, input.timestamp, input.ranges, input.intensities);
  input.bytes = FormatResponse(FormatScanCommand(command), "99", lines.value());
  return input;
}

Input MakeOther(std::mt19937_64& rng) {
  Input input;
  switch (Uniform(rng, 0, 2)) {
    case 0: {
      SensorSpec spec{"URG-04LX(Hokuyo Automatic Co.,Ltd.)", 20, 5600, 1024, 44, 725, 384, 600};
      std::vector<std::string> lines;
      for (const std::string& line : FormatSpec(spec)) lines.push_back(line + ";" + Checksum(line));
      // FormatResponse appends one more checksum per line; PP lines carry theirs after ';', so
      // build the text by hand.
      input.bytes = "PP\n" + WithChecksum("00") + "\n";
      for (const std::string& line : lines) input.bytes += line + "\n";
      input.bytes += "\n";
      break;
    }
    case 1:
      input.bytes = FormatResponse("TM1", "00", {Encode(static_cast<std::uint32_t>(Uniform(rng, 0, 1 << 23)), 4).value()});
      break;
    default: {
      input.noise = true;
      const int length = Uniform(rng, 1, 300);
      for (int i = 0; i < length; ++i) input.bytes += static_cast<char>(Uniform(rng, 0, 255));
      break;
    }
  }
  return input;
}

void Damage(std::mt19937_64& rng, std::string* bytes) {
  const int edits = Uniform(rng, 1, 4);
  for (int e = 0; e < edits && !bytes->empty(); ++e) {
    const std::size_t pos = static_cast<std::size_t>(Uniform(rng, 0, static_cast<int>(bytes->size()) - 1));
    switch (Uniform(rng, 0, 5)) {
      case 0: (*bytes)[pos] = static_cast<char>((*bytes)[pos] ^ (1 << Uniform(rng, 0, 7))); break;
      case 1: bytes->erase(pos, static_cast<std::size_t>(Uniform(rng, 1, 80))); break;
      case 2: bytes->resize(pos); break;
      case 3: {
        std::string noise;
        for (int i = Uniform(rng, 1, 40); i > 0; --i) noise += static_cast<char>(Uniform(rng, 0, 255));
        bytes->insert(pos, noise);
        break;
      }
      case 4: bytes->insert(pos, Uniform(rng, 0, 1) ? "\n" : "\n\n"); break;
      default: {
        const std::size_t length = std::min<std::size_t>(bytes->size() - pos, static_cast<std::size_t>(Uniform(rng, 1, 200)));
        bytes->insert(static_cast<std::size_t>(Uniform(rng, 0, static_cast<int>(bytes->size()))), bytes->substr(pos, length));
        break;
      }
    }
  }
}

// Puts one framed response through every parser; returns whether ParseScan accepted it.
bool ParseEverything(const std::string& framed, FuzzStats* stats) {
  const Result<Response> response = ParseResponse(framed);
  if (!response.ok()) return false;
  ++stats->parsed;
  const Result<std::map<std::string, std::string>> info = ParseInfo(response.value());
  if (info.ok()) (void)ParseSpec(info.value());
  (void)ParseTime(response.value());
  const bool scan = ParseScan(response.value()).ok();
  if (scan) ++stats->scans_decoded;
  return scan;
}

void CheckOracle(const Input& input, FuzzStats* stats) {
  const auto fail = [&](const std::string& what) {
    if (stats->oracle_failures++ == 0) stats->first_failure = what + " for input " + std::to_string(stats->inputs);
  };
  const Result<Response> response = ParseResponse(input.bytes);
  if (!response.ok()) return fail("pristine response rejected: " + response.error());
  if (!input.is_scan) return;
  const Result<ScanFrame> frame = ParseScan(response.value());
  if (!frame.ok()) return fail("pristine scan rejected: " + frame.error());
  const ScanFrame& f = frame.value();
  if (f.timestamp_ms != input.timestamp || f.ranges_mm != input.ranges || f.intensities != input.intensities ||
      FormatScanCommand(f.command) != FormatScanCommand(input.command)) {
    fail("pristine scan decoded to different values");
  }
}

}  // namespace

FuzzStats FuzzFrameParser(std::uint64_t seed, std::size_t inputs) {
  std::mt19937_64 rng(seed);
  FuzzStats stats;
  ResponseFramer framer(kFuzzMaxResponse);
  for (std::size_t n = 0; n < inputs; ++n) {
    Input input = Uniform(rng, 0, 3) == 0 ? MakeOther(rng) : MakeScan(rng);
    ++stats.inputs;
    input.pristine = Uniform(rng, 0, 2) == 0;
    if (input.pristine) {
      ++stats.pristine;
      if (!input.noise) CheckOracle(input, &stats);
    } else {
      Damage(rng, &input.bytes);
    }
    if (input.is_scan) framer.SetResyncPrefix(FormatScanCommand(input.command).substr(0, 13));
    std::size_t pos = 0;
    while (pos < input.bytes.size()) {
      const std::size_t chunk = std::min<std::size_t>(input.bytes.size() - pos, static_cast<std::size_t>(Uniform(rng, 1, 512)));
      framer.Push(std::string_view(input.bytes).substr(pos, chunk));
      pos += chunk;
      stats.bytes += chunk;
      stats.max_buffered = std::max(stats.max_buffered, framer.buffered_bytes());
      while (std::optional<std::string> framed = framer.Next()) {
        ++stats.framed;
        const bool decoded = ParseEverything(*framed, &stats);
        if (decoded && !input.pristine && input.is_scan) ++stats.damaged_accepted;
      }
    }
  }
  return stats;
}

}  // namespace sar_slam::core::scip
