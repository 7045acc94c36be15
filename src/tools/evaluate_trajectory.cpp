// evaluate_trajectory REF.tum EST.tum [--max-dt S] [--far M]: accuracy of an estimated trajectory
// against a reference (core/eval/trajectory_error.h). The last line is
// `RESULT ate=<m> rel=<m> far=<m> matched=<n>/<total>`.
#include "sar_slam/core/eval/trajectory_error.h"
#include "sar_slam/core/io/text_fields.h"
#include "sar_slam/core/io/tum.h"

#include <filesystem>
#include <iostream>
#include <string>
#include <utility>

namespace {

const char kUsage[] = "usage: evaluate_trajectory REF.tum EST.tum [--max-dt SECONDS] [--far METRES]\n";

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> files;
  double max_dt = 0.05, far = 10.0;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--max-dt" || arg == "--far") {
      if (i + 1 >= argc || !sar_slam::core::ParsePositiveArgument(argv[i + 1], arg == "--far" ? &far : &max_dt)) {
        std::cerr << "evaluate_trajectory: " << arg << " needs a positive number\n" << kUsage;
        return 2;
      }
      ++i;
    } else if (arg == "-h" || arg == "--help") {
      std::cout << kUsage;
      return 0;
    } else if (arg.rfind("--", 0) == 0) {
      std::cerr << "evaluate_trajectory: unknown option '" << arg << "'\n" << kUsage;
      return 2;
    } else {
      files.push_back(arg);
    }
  }
  if (files.size() != 2) {
    std::cerr << kUsage;
    return 2;
  }
  for (const std::string& file : files) {
    std::error_code ec;
    const bool exists = std::filesystem::exists(file, ec);
    if (!exists || std::filesystem::is_directory(file, ec)) {  // a pipe or <(...) is fine
      std::cerr << "evaluate_trajectory: " << file << ": " << (exists ? "a folder, not a trajectory file" : "no such file")
                << "\n";
      return 1;
    }
  }
  sar_slam::core::TumReadResult ref, est;
  try {
    ref = sar_slam::core::ReadTumFile(files[0]);
    est = sar_slam::core::ReadTumFile(files[1]);
  } catch (const std::exception& e) {
    std::cerr << "evaluate_trajectory: " << e.what() << "\n";
    return 1;
  }
  for (const auto* r : {&ref, &est}) {
    const std::string& name = r == &ref ? files[0] : files[1];
    if (!r->errors.empty()) {
      std::cerr << "evaluate_trajectory: " << name << ": " << r->errors.size() << " malformed lines skipped, first: "
                << r->errors.front().message << " (line " << r->errors.front().line << ")\n";
    }
  }
  if (ref.poses.empty() || est.poses.empty()) {
    std::cerr << "evaluate_trajectory: " << (ref.poses.empty() ? files[0] : files[1]) << " has no pose\n";
    return 1;
  }
  const auto error = sar_slam::core::EvaluateTrajectory(ref.poses, est.poses, max_dt, far);
  for (const auto& [name, repeated] : {std::pair{files[0], error.repeated_reference_stamps},
                                       std::pair{files[1], error.repeated_estimate_stamps}}) {
    if (repeated > 0) {
      std::cerr << "evaluate_trajectory: warning: " << name << ": " << repeated
                << " poses repeat an earlier pose's stamp; of poses sharing a stamp the first in the file is used\n";
    }
  }
  if (error.backward_reference_stamps > 0) {
    std::cerr << "evaluate_trajectory: warning: " << files[0] << ": " << error.backward_reference_stamps
              << " poses are older than the one before them; the relations follow the file's order (the order the"
                 " trajectory was driven in)\n";
  }
  std::cout << sar_slam::core::FormatTrajectoryError(error);
  return error.matched == 0 ? 1 : 0;
}
