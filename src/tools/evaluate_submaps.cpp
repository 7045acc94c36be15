// evaluate_submaps REF.tum SUBMAPS.json [--max-dt S] [--tolerance M DEG]: the relative poses between
// consecutive sub-map start poses against a reference trajectory (core/eval/submap_error.h). The
// last line is `RESULT within=<k>/<n> frac=<f>` (defaults: within 0.05 m and 1 deg).
#include "sar_slam/core/dpslam/submap_io.h"
#include "sar_slam/core/eval/submap_error.h"
#include "sar_slam/core/io/text_fields.h"
#include "sar_slam/core/io/tum.h"

#include <iostream>
#include <string>
#include <vector>

namespace {

const char kUsage[] = "usage: evaluate_submaps REF.tum SUBMAPS.json [--max-dt SECONDS] [--tolerance METRES DEGREES]\n";

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> files;
  double max_dt = 0.05, metres = 0.05, degrees = 1.0;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--max-dt") {
      if (i + 1 >= argc || !sar_slam::core::ParsePositiveArgument(argv[i + 1], &max_dt)) {
        std::cerr << "evaluate_submaps: --max-dt needs a positive number\n" << kUsage;
        return 2;
      }
      ++i;
    } else if (arg == "--tolerance") {
      if (i + 2 >= argc || !sar_slam::core::ParsePositiveArgument(argv[i + 1], &metres) ||
          !sar_slam::core::ParsePositiveArgument(argv[i + 2], &degrees)) {
        std::cerr << "evaluate_submaps: --tolerance needs two positive numbers (metres, degrees)\n" << kUsage;
        return 2;
      }
      i += 2;
    } else if (arg == "-h" || arg == "--help") {
      std::cout << kUsage;
      return 0;
    } else {
      files.push_back(arg);
    }
  }
  if (files.size() != 2) {
    std::cerr << kUsage;
    return 2;
  }
  sar_slam::core::TumReadResult ref;
  std::vector<sar_slam::core::SubmapRecord> submaps;
  try {
    ref = sar_slam::core::ReadTumFile(files[0]);
    submaps = sar_slam::core::ReadSubmapsJson(files[1]);
  } catch (const std::exception& e) {
    std::cerr << "evaluate_submaps: " << e.what() << "\n";
    return 1;
  }
  if (!ref.errors.empty()) {
    std::cerr << "evaluate_submaps: " << files[0] << ": " << ref.errors.size() << " malformed lines skipped, first: "
              << ref.errors.front().message << " (line " << ref.errors.front().line << ")\n";
  }
  if (ref.poses.empty()) {
    std::cerr << "evaluate_submaps: " << files[0] << " has no pose\n";
    return 1;
  }
  if (submaps.size() < 2) {
    std::cerr << "evaluate_submaps: " << files[1] << " has " << submaps.size()
              << " sub-maps; two are needed for one relative pose\n";
    return 1;
  }
  sar_slam::core::Trajectory2D starts;
  for (const sar_slam::core::SubmapRecord& r : submaps) starts.push_back(r.start);
  const auto error = sar_slam::core::EvaluateSubmapChain(ref.poses, starts, max_dt, metres, degrees);
  std::cout << sar_slam::core::FormatSubmapChainError(error);
  return error.errors.empty() ? 1 : 0;
}
