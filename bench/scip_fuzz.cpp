// The long fuzz run of the SCIP 2.0 frame parser: bench/scip_fuzz_sanitized.sh builds this with
// ASan and UBSan and runs 10^6 inputs (the unit tests run 2 x 10^4 in every `make test`).
//
// Usage: scip_fuzz [INPUTS [SEED]]; exits 1 when a pristine frame failed to decode to its values
// (a crash or a sanitizer report ends the process on its own, with the sanitizers' exit code).
#include "sar_slam/core/drivers/scip_fuzz.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

int main(int argc, char** argv) {
  const std::size_t inputs = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 1000000;
  const std::uint64_t seed = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 1;
  const auto start = std::chrono::steady_clock::now();
  const sar_slam::core::scip::FuzzStats stats = sar_slam::core::scip::FuzzFrameParser(seed, inputs);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("inputs=%zu pristine=%zu bytes=%zu framed=%zu parsed=%zu scans_decoded=%zu damaged_accepted=%zu "
              "max_buffered=%zu oracle_failures=%zu seconds=%.1f\n",
              stats.inputs, stats.pristine, stats.bytes, stats.framed, stats.parsed, stats.scans_decoded,
              stats.damaged_accepted, stats.max_buffered, stats.oracle_failures, seconds);
  if (stats.oracle_failures > 0) {
    std::printf("first failure: %s\n", stats.first_failure.c_str());
    return 1;
  }
  std::printf("RESULT fuzz inputs=%zu crashes=0 oracle_failures=0\n", stats.inputs);
  return 0;
}
