#include "sar_slam/core/io/line_issues.h"

namespace sar_slam::core {

const char* LineProblemName(LineProblem problem) {
  switch (problem) {
    case LineProblem::kTruncated:
      return "truncated";
    case LineProblem::kWrongBeamCount:
      return "wrong beam count";
    case LineProblem::kBadCount:
      return "bad count field";
    case LineProblem::kNonFinite:
      return "NaN or inf";
    case LineProblem::kTextInNumberField:
      return "text in a number field";
    case LineProblem::kExtraFields:
      return "extra fields";
    case LineProblem::kUnknownLine:
      return "not a message";
    case LineProblem::kLaserWithoutOdometry:
      return "laser without odometry";
  }
  return "unknown problem";
}

void LineIssues::Add(std::size_t line, LineProblem problem, const std::string& what) {
  issues_.push_back({line, problem, "line " + std::to_string(line) + ": " + what});
  ++counts_[problem];
}

std::size_t LineIssues::count(LineProblem problem) const {
  const auto it = counts_.find(problem);
  return it == counts_.end() ? 0 : it->second;
}

}  // namespace sar_slam::core
