// Internal to the log readers: the problem a field parse reports, as a LineIssue reason and text.
#pragma once

#include "sar_slam/core/io/line_issues.h"
#include "sar_slam/core/io/text_fields.h"

#include <optional>
#include <string>
#include <string_view>

namespace sar_slam::core::io_detail {

struct Problem {
  LineProblem kind;
  std::string what;
};

/// nullopt for kOk; else "LABEL (field K) 'text' is not EXPECTED" (or "is not finite", "is out of
/// range") with its LineProblem. `index` is 0-based; the text names it 1-based.
inline std::optional<Problem> FieldProblem(FieldParse parse, const std::string& label, std::size_t index,
                                           std::string_view field, const char* expected = "a number") {
  const std::string where = label + " (field " + std::to_string(index + 1) + ") " + QuoteField(field);
  switch (parse) {
    case FieldParse::kOk:
      return std::nullopt;
    case FieldParse::kNonFinite:
      return Problem{LineProblem::kNonFinite, where + " is not finite"};
    case FieldParse::kOutOfRange:
      return Problem{LineProblem::kTextInNumberField, where + " is out of range"};
    case FieldParse::kNotANumber:
      break;
  }
  return Problem{LineProblem::kTextInNumberField, where + " is not " + expected};
}

}  // namespace sar_slam::core::io_detail
