// Splitting and strict number parsing for whitespace-separated text logs (CARMEN, DP-SLAM,
// tinySLAM). Strict means: a field is a number only if all of it is one, so "1.5x" or "abc" in a
// number field is an error instead of a silent 1.5 or 0 (what atof or istream >> would give).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace sar_slam::core {

/// The fields of one line, split on spaces, tabs and a trailing '\r' (files written on Windows).
/// Views into `line`: they are valid while `line` is.
std::vector<std::string_view> SplitFields(std::string_view line);

/// What became of parsing one field.
enum class FieldParse {
  kOk,
  kNotANumber,  ///< text, or a number followed by text ("abc", "1.5x", "")
  kNonFinite,   ///< "nan", "inf" and their spellings: numbers, but never a valid measurement here
  kOutOfRange,  ///< an integer that does not fit, or a real that overflows a double
};

/// Parses the whole of `field` as a finite double (locale-independent, std::from_chars).
/// `value` is written only on kOk.
FieldParse ParseReal(std::string_view field, double* value);

/// Parses the whole of `field` as a decimal integer (no sign '+', no fraction, no exponent).
FieldParse ParseInteger(std::string_view field, std::int64_t* value);

/// One command-line value, parsed like a log field (the whole text, no spaces, finite): a real in
/// [min, max]. @return false when it is not one; `value` is then left as it was.
bool ParseRealArgument(std::string_view text, double min, double max, double* value);

/// ... a real greater than zero (a tolerance, a time step, a distance).
bool ParsePositiveArgument(std::string_view text, double* value);

/// ... an unsigned decimal integer in [min, max] (a seed, a count; no sign, no fraction).
bool ParseCountArgument(std::string_view text, std::uint64_t min, std::uint64_t max, std::uint64_t* value);

/// A field quoted for an error message, shortened to 24 characters: 'abc', '1.5x', '0123456789...'.
std::string QuoteField(std::string_view field);

}  // namespace sar_slam::core
