#include "sar_slam/core/io/line_issues.h"

#include <algorithm>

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

std::string DescribeLineIssues(const LineIssues& issues, std::size_t max_listed, const std::string& indent) {
  if (issues.total() == 0) return "none";
  std::string text;
  for (const auto& [problem, count] : issues.counts()) {
    text += (text.empty() ? "" : ", ") + std::to_string(count) + " " + LineProblemName(problem);
  }
  text = std::to_string(issues.total()) + " (" + text + ")";
  const std::size_t listed = std::min(max_listed, issues.total());
  for (std::size_t i = 0; i < listed; ++i) text += "\n" + indent + issues.issues()[i].message;
  if (listed < issues.total()) text += "\n" + indent + "... and " + std::to_string(issues.total() - listed) + " more";
  return text;
}

}  // namespace sar_slam::core
