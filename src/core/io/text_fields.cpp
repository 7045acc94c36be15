#include "sar_slam/core/io/text_fields.h"

#include <charconv>
#include <cmath>
#include <system_error>

namespace sar_slam::core {
namespace {

bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f' || c == '\n'; }

}  // namespace

std::vector<std::string_view> SplitFields(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && IsSpace(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !IsSpace(line[i])) ++i;
    if (i > start) fields.push_back(line.substr(start, i - start));
  }
  return fields;
}

FieldParse ParseReal(std::string_view field, double* value) {
  double parsed = 0.0;
  const char* end = field.data() + field.size();
  const auto [stop, error] = std::from_chars(field.data(), end, parsed);
  if (error == std::errc::result_out_of_range) return FieldParse::kOutOfRange;
  if (error != std::errc() || stop != end) return FieldParse::kNotANumber;
  if (!std::isfinite(parsed)) return FieldParse::kNonFinite;
  *value = parsed;
  return FieldParse::kOk;
}

FieldParse ParseInteger(std::string_view field, std::int64_t* value) {
  std::int64_t parsed = 0;
  const char* end = field.data() + field.size();
  const auto [stop, error] = std::from_chars(field.data(), end, parsed);
  if (error == std::errc::result_out_of_range) return FieldParse::kOutOfRange;
  if (error != std::errc() || stop != end) {
    // "nan" is not an integer, but it is worth naming as a non-finite value rather than as text.
    double real = 0.0;
    if (ParseReal(field, &real) == FieldParse::kNonFinite) return FieldParse::kNonFinite;
    return FieldParse::kNotANumber;
  }
  *value = parsed;
  return FieldParse::kOk;
}

bool ParseRealArgument(std::string_view text, double min, double max, double* value) {
  double parsed = 0.0;
  if (ParseReal(text, &parsed) != FieldParse::kOk || parsed < min || parsed > max) return false;
  *value = parsed;
  return true;
}

bool ParsePositiveArgument(std::string_view text, double* value) {
  double parsed = 0.0;
  if (ParseReal(text, &parsed) != FieldParse::kOk || !(parsed > 0.0)) return false;
  *value = parsed;
  return true;
}

bool ParseCountArgument(std::string_view text, std::uint64_t min, std::uint64_t max, std::uint64_t* value) {
  std::uint64_t parsed = 0;
  const char* end = text.data() + text.size();
  const auto [stop, error] = std::from_chars(text.data(), end, parsed);
  if (error != std::errc() || stop != end || parsed < min || parsed > max) return false;
  *value = parsed;
  return true;
}

std::string QuoteField(std::string_view field) {
  constexpr std::size_t kMaxShown = 24;
  if (field.size() <= kMaxShown) return "'" + std::string(field) + "'";
  return "'" + std::string(field.substr(0, kMaxShown)) + "...'";
}

}  // namespace sar_slam::core
