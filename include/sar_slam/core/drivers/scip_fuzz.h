// A seeded random fuzzer of the SCIP 2.0 frame parser (scip.h), shared by the short run in the
// unit tests and the long run of bench/scip_fuzz (10^6 inputs under ASan and UBSan).
//
// Each input is a response the way a sensor sends it (a scan in MD, MS or ME encoding, a PP
// answer, a TM answer) or bytes of pure noise; most are then damaged the ways a serial line
// damages data: flipped bits, dropped and inserted runs, truncation, spliced garbage. Inputs are
// streamed through one ResponseFramer in random chunk sizes and every framed response is put
// through every parser. Pristine inputs are also parsed on their own and must decode to exactly
// the values they were built from (the oracle), so the fuzzer catches wrong decoding as well as
// crashes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace sar_slam::core::scip {

struct FuzzStats {
  std::size_t inputs = 0;            ///< inputs generated
  std::size_t pristine = 0;          ///< inputs left undamaged
  std::size_t bytes = 0;             ///< bytes streamed into the framer
  std::size_t framed = 0;            ///< responses the framer produced
  std::size_t parsed = 0;            ///< responses ParseResponse accepted
  std::size_t scans_decoded = 0;     ///< responses ParseScan accepted
  std::size_t damaged_accepted = 0;  ///< damaged inputs that still decoded (a checksum collision)
  std::size_t max_buffered = 0;      ///< the framer's largest buffer, bytes
  std::size_t oracle_failures = 0;   ///< pristine inputs that did not decode to their values
  std::string first_failure;         ///< what the first oracle failure was
};

/// Runs `inputs` fuzz inputs drawn from std::mt19937_64(seed). Never throws on generated data: a
/// parser that throws or crashes is the bug this exists to find.
FuzzStats FuzzFrameParser(std::uint64_t seed, std::size_t inputs);

}  // namespace sar_slam::core::scip
