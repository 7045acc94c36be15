// SCIP 2.0 decoding against frames computed by hand from the protocol specification: checksums
// are (sum of bytes & 0x3F) + 0x30, numbers 6 bits per character offset by 0x30.
#include "sar_slam/core/drivers/scip.h"
#include "sar_slam/core/drivers/scip_fuzz.h"

#include <gtest/gtest.h>

#include <cmath>

namespace sar_slam::core::scip {
namespace {

// "MD0044004601000": MD, steps 44..46, cluster 1, interval 0, unlimited scans. Time 1000 ms is
// 0,0,15,40 -> "00?X" (sum 0xF7 -> 'g'); ranges 5432, 1234, 20 mm -> "1Dh" "0CB" "00D" (sum 0x236 -> 'f').
constexpr char kMdFrame[] = "MD0044004601000\n99b\n00?Xg\n1Dh0CB00Df\n";

TEST(ScipCharacters, ChecksumsOfTheSpecificationExamples) {
  EXPECT_EQ(Checksum("00"), 'P');
  EXPECT_EQ(Checksum("99"), 'b');
  EXPECT_EQ(Checksum("DMIN:20"), '4');
  EXPECT_EQ(Checksum("DMAX:5600"), '_');
  EXPECT_EQ(Checksum(""), '0');
  EXPECT_EQ(WithChecksum("00?X"), "00?Xg");
}

TEST(ScipCharacters, DecodesTwoThreeAndFourCharacters) {
  EXPECT_EQ(Decode("CB"), 1234u);      // 19 * 64 + 18
  EXPECT_EQ(Decode("1Dh"), 5432u);     // 1 * 4096 + 20 * 64 + 56
  EXPECT_EQ(Decode("00?X"), 1000u);
  EXPECT_EQ(Decode("oo"), 4095u);      // the largest 2-character value
  EXPECT_EQ(Decode("oooo"), (1u << 24) - 1);
  EXPECT_EQ(Decode("0"), 0u);
  EXPECT_FALSE(Decode(""));
  EXPECT_FALSE(Decode("00000"));
  EXPECT_FALSE(Decode("/0"));          // 0x2F, one below the alphabet
  EXPECT_FALSE(Decode("0p"));          // 0x70, one above it
}

TEST(ScipCharacters, EncodesWithinTheWidthOnly) {
  EXPECT_EQ(Encode(1234, 2), "CB");
  EXPECT_EQ(Encode(5432, 3), "1Dh");
  EXPECT_EQ(Encode(4095, 2), "oo");
  EXPECT_FALSE(Encode(4096, 2));
  EXPECT_FALSE(Encode(1, 0));
  EXPECT_FALSE(Encode(1, 5));
  for (std::uint32_t v : {0u, 1u, 63u, 64u, 262143u}) EXPECT_EQ(Decode(Encode(v, 3).value()), v);
}

TEST(ScipFraming, SplitsAStreamFedByteByByte) {
  ResponseFramer framer;
  const std::string stream = std::string("QT\n00P\n\n") + kMdFrame + "\n";
  std::vector<std::string> responses;
  for (char c : stream) {
    framer.Push(std::string(1, c));
    while (auto r = framer.Next()) responses.push_back(*r);
  }
  ASSERT_EQ(responses.size(), 2u);
  EXPECT_EQ(responses[0], "QT\n00P\n");
  EXPECT_EQ(responses[1], kMdFrame);
  EXPECT_EQ(framer.buffered_bytes(), 0u);
}

TEST(ScipFraming, ResyncPrefixSeparatesATruncatedScanFromTheNextOne) {
  ResponseFramer framer;
  framer.SetResyncPrefix("MD00440046010");
  // The first scan lost its data line and its terminator on the wire; garbage precedes the second.
  framer.Push(std::string("MD0044004601000\n99b\n00?Xg\n1Dh0") + "#%&" + kMdFrame + "\n");
  const auto damaged = framer.Next();
  ASSERT_TRUE(damaged);
  EXPECT_EQ(*damaged, "MD0044004601000\n99b\n00?Xg\n1Dh0#%&\n");
  EXPECT_FALSE(ParseScan(ParseResponse(*damaged).value()).ok());
  const auto good = framer.Next();
  ASSERT_TRUE(good);
  EXPECT_EQ(*good, kMdFrame);
}

TEST(ScipFraming, NoiseWithoutAnEmptyLineIsDiscardedAtTheBound) {
  ResponseFramer framer(64);
  framer.Push(std::string(100, 'x') + "\nQT\n00P");
  EXPECT_EQ(framer.discarded_bytes(), 101u);  // everything up to and including the last LF
  framer.Push("\n\n");
  EXPECT_EQ(framer.Next(), std::optional<std::string>("QT\n00P\n"));
}

TEST(ScipResponse, ParsesEchoStatusAndLines) {
  const Response r = ParseResponse(kMdFrame).value();
  EXPECT_EQ(r.echo, "MD0044004601000");
  EXPECT_EQ(r.status, "99");
  EXPECT_EQ(r.lines, (std::vector<std::string>{"00?Xg", "1Dh0CB00Df"}));
  EXPECT_EQ(ParseResponse("SCIP2.0\n0\n").value().status, "0");
  EXPECT_EQ(ParseResponse("SCIP2.0\n0Ee\n").value().status, "0E");
}

TEST(ScipResponse, RejectsBadStatusLinesAndControlBytes) {
  EXPECT_NE(ParseResponse("MD0044004601000\n99c\n").error().find("fails its checksum (expected 'b')"), std::string::npos);
  EXPECT_NE(ParseResponse("QT\n0\n").error().find("has 1 characters, expected 3"), std::string::npos);
  EXPECT_NE(ParseResponse("QT\n").error().find("no status line"), std::string::npos);
  EXPECT_NE(ParseResponse("").error().find("empty response"), std::string::npos);
  EXPECT_NE(ParseResponse(std::string("QT\n00P\n\x01\n")).error().find("non-printable byte 1"), std::string::npos);
}

TEST(ScipScan, DecodesTheHandComputedMdFrame) {
  const ScanFrame frame = ParseScan(ParseResponse(kMdFrame).value()).value();
  EXPECT_EQ(frame.command.start_step, 44);
  EXPECT_EQ(frame.command.end_step, 46);
  EXPECT_EQ(frame.command.Beams(), 3);
  EXPECT_EQ(frame.timestamp_ms, 1000u);
  EXPECT_EQ(frame.ranges_mm, (std::vector<std::uint32_t>{5432, 1234, 20}));
  EXPECT_TRUE(frame.intensities.empty());
}

TEST(ScipScan, DecodesMeRangesAndIntensitiesAndMsTwoCharacters) {
  // ME, step 384 only: range 5432 "1Dh", intensity 1234 "0CB"; sum of "1Dh0CB" -> 'B'.
  const ScanFrame me = ParseScan(ParseResponse("ME0384038401000\n99b\n00?Xg\n1Dh0CBB\n").value()).value();
  EXPECT_EQ(me.ranges_mm, std::vector<std::uint32_t>{5432});
  EXPECT_EQ(me.intensities, std::vector<std::uint32_t>{1234});
  // MS, steps 0..1: "CB" "CB", sum 2 * 0x85 = 0x10A -> 0x0A + 0x30 = ':'.
  const ScanFrame ms = ParseScan(ParseResponse("MS0000000101000\n99b\n00?Xg\nCBCB:\n").value()).value();
  EXPECT_EQ(ms.ranges_mm, (std::vector<std::uint32_t>{1234, 1234}));
}

TEST(ScipScan, ClusterAndTagComeFromTheEcho) {
  ScanCommand command;
  command.start_step = 44;
  command.end_step = 725;
  command.cluster = 3;
  command.count = 5;
  command.tag = "abc";
  EXPECT_EQ(FormatScanCommand(command), "MD0044072503005;abc");
  EXPECT_EQ(command.Beams(), 228);  // ceil(682 / 3)
  const ScanCommand parsed = ParseScanCommand("MD0044072503005;abc").value();
  EXPECT_EQ(parsed.cluster, 3);
  EXPECT_EQ(parsed.count, 5);
  EXPECT_EQ(parsed.tag, "abc");
  EXPECT_FALSE(ParseScanCommand("MD0044072503x05").ok());
  EXPECT_FALSE(ParseScanCommand("MX0044072503005").ok());
  EXPECT_NE(ParseScanCommand("MD0725004401000").error().find("end step must not be below"), std::string::npos);
}

TEST(ScipScan, EveryBlockChecksumIsCheckedAndNamed) {
  ScanCommand command;
  command.start_step = 0;
  command.end_step = 29;  // 30 beams x 3 = 90 characters: blocks of 64 and 26
  std::vector<std::uint32_t> ranges(30, 5432);
  const std::vector<std::string> lines = FormatScanLines(command, 1000, ranges, {}).value();
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[1].size(), 64u);
  EXPECT_EQ(lines[2].size(), 26u);
  std::string text = FormatResponse(FormatScanCommand(command), "99", lines);
  EXPECT_EQ(ParseScan(ParseResponse(text).value()).value().ranges_mm, ranges);
  // Damage one character of the second block: the parser names it.
  text[text.rfind("1Dh")] = '2';
  const Result<ScanFrame> bad = ParseScan(ParseResponse(text).value());
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().find("data block 2 of scan 'MD0000002901000' fails its checksum"), std::string::npos);
}

TEST(ScipScan, RejectsWrongCountsAndStatuses) {
  // One beam short: 2 values for a 3-step command ("1Dh0CB" -> 'B').
  EXPECT_NE(ParseScan(ParseResponse("MD0044004601000\n99b\n00?Xg\n1Dh0CBB\n").value()).error().find(
                "holds 6 data characters, expected 9 for 3 beams"),
            std::string::npos);
  // The acknowledgement of a continuous scan carries no data.
  EXPECT_NE(ParseScan(ParseResponse("MD0044004601000\n00P\n").value()).error().find("not '99'"), std::string::npos);
  EXPECT_NE(ParseScan(ParseResponse("MD0044004601000\n04T\n").value()).error().find("end step is out of range"),
            std::string::npos);
  EXPECT_FALSE(FormatScanLines(ScanCommand{ScanEncoding::kRange2, 0, 0, 1, 0, 0, ""}, 0, {4096}, {}).ok());
}

TEST(ScipInfo, ParsesTheUrg04lxPpAnswer) {
  const std::string pp =
      "PP\n00P\nMODL:URG-04LX(Hokuyo Automatic Co.,Ltd.);N\nDMIN:20;4\nDMAX:5600;_\nARES:1024;\\\n"
      "AMIN:44;7\nAMAX:725;o\nAFRT:384;6\nSCAN:600;e\n";
  const auto info = ParseInfo(ParseResponse(pp).value()).value();
  const SensorSpec spec = ParseSpec(info).value();
  EXPECT_EQ(spec.model, "URG-04LX(Hokuyo Automatic Co.,Ltd.)");
  EXPECT_EQ(spec.dmin_mm, 20);
  EXPECT_EQ(spec.dmax_mm, 5600);
  EXPECT_EQ(spec.ares, 1024);
  EXPECT_EQ(spec.amin, 44);
  EXPECT_EQ(spec.amax, 725);
  EXPECT_EQ(spec.afrt, 384);
  EXPECT_EQ(spec.scan_rpm, 600);
  EXPECT_DOUBLE_EQ(spec.StepAngle(44), -340.0 * 2.0 * M_PI / 1024.0);
  EXPECT_DOUBLE_EQ(spec.StepAngle(384), 0.0);
  EXPECT_DOUBLE_EQ(spec.ScanPeriod(), 0.1);
  EXPECT_DOUBLE_EQ(spec.StepTime(), 0.1 / 1024.0);
  // Format and parse agree.
  std::map<std::string, std::string> round;
  for (const std::string& line : FormatSpec(spec)) round[line.substr(0, 4)] = line.substr(5);
  EXPECT_EQ(round, info);
}

TEST(ScipInfo, RejectsChecksumsMissingKeysAndImpossibleSpecs) {
  EXPECT_NE(ParseInfo(ParseResponse("PP\n00P\nDMIN:20;5\n").value()).error().find(
                "('DMIN:20') fails its checksum (got '5', expected '4')"),
            std::string::npos);
  EXPECT_NE(ParseInfo(ParseResponse("PP\n00P\nDMIN:20\n").value()).error().find("does not end in ';'"),
            std::string::npos);
  EXPECT_NE(ParseInfo(ParseResponse("PP\n0Aa\n").value()).error().find("status '0A'"), std::string::npos);
  const Result<SensorSpec> missing = ParseSpec({{"DMIN", "20"}});
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.status().problems().size(), 7u);  // MODL DMAX ARES AMIN AMAX AFRT SCAN
  EXPECT_NE(ParseSpec({{"MODL", "x"}, {"DMIN", "20"}, {"DMAX", "10"}, {"ARES", "1024"}, {"AMIN", "44"},
                       {"AMAX", "725"}, {"AFRT", "384"}, {"SCAN", "600"}})
                .error()
                .find("DMIN >= DMAX"),
            std::string::npos);
}

TEST(ScipTime, ParsesTm1) {
  EXPECT_EQ(ParseTime(ParseResponse("TM1\n00P\n00?Xg\n").value()).value(), 1000u);
  EXPECT_FALSE(ParseTime(ParseResponse("TM1\n00P\n00?Xh\n").value()).ok());
  EXPECT_FALSE(ParseTime(ParseResponse("TM1\n00P\n").value()).ok());
}

// The short fuzz run of `make test`; bench/scip_fuzz runs 10^6 inputs under ASan and UBSan.
TEST(ScipFuzz, TwentyThousandSeededInputsDecodeOrAreRejected) {
  const FuzzStats stats = FuzzFrameParser(42, 20000);
  EXPECT_EQ(stats.inputs, 20000u);
  EXPECT_EQ(stats.oracle_failures, 0u) << stats.first_failure;
  EXPECT_GT(stats.pristine, 6000u);
  EXPECT_GT(stats.scans_decoded, stats.pristine / 2);
  EXPECT_LE(stats.max_buffered, 4096u + 512u);  // the framer's bound plus one chunk
}

}  // namespace
}  // namespace sar_slam::core::scip
