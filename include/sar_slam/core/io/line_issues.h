// Malformed lines of a text log: each is reported with its line number and a reason, counted, and
// skipped. Shared by the CARMEN, DP-SLAM and tinySLAM readers so their summaries read alike.
#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <vector>

namespace sar_slam::core {

/// Why a line was skipped.
enum class LineProblem {
  kTruncated,            ///< fewer fields than the message needs
  kWrongBeamCount,       ///< the declared beam count does not match the readings on the line
  kBadCount,             ///< a count field (beams, remissions) is not a usable non-negative integer
  kNonFinite,            ///< "nan" or "inf" in a number field
  kTextInNumberField,    ///< text (or an overflowing number) where a number must be
  kExtraFields,          ///< more fields than the message has
  kUnknownLine,          ///< not a message of the format at all
  kLaserWithoutOdometry  ///< DP-SLAM: a Laser line with no good Odometry line before it
};

/// Short, stable name of a problem for summaries: "truncated", "wrong beam count", ...
const char* LineProblemName(LineProblem problem);

struct LineIssue {
  std::size_t line = 0;  ///< 1-based line number in the file
  LineProblem problem = LineProblem::kUnknownLine;
  std::string message;   ///< "line 12: FLASER declares 180 beams but carries 179 readings"
};

/// The malformed lines of one read, in file order, and their count per problem.
class LineIssues {
 public:
  /// Records a skipped line; `what` is the reason without the "line N: " prefix.
  void Add(std::size_t line, LineProblem problem, const std::string& what);

  const std::vector<LineIssue>& issues() const { return issues_; }
  const std::map<LineProblem, std::size_t>& counts() const { return counts_; }
  std::size_t count(LineProblem problem) const;
  std::size_t total() const { return issues_.size(); }

 private:
  std::vector<LineIssue> issues_;
  std::map<LineProblem, std::size_t> counts_;
};

/// The total and the count per reason on one line ("3 (2 truncated, 1 NaN or inf)"; "none"), then the messages of the
/// first `max_listed` issues, one per line, each indented by `indent`, and "... and N more".
std::string DescribeLineIssues(const LineIssues& issues, std::size_t max_listed = 20,
                               const std::string& indent = "    ");

}  // namespace sar_slam::core
