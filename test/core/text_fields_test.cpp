// Strict parsing of log fields and command-line values (core/io/text_fields.h).
#include "sar_slam/core/io/text_fields.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>

namespace sar_slam::core {
namespace {

TEST(TextFields, ParseRealTakesOnlyAWholeFiniteNumber) {
  double v = -1.0;
  EXPECT_EQ(ParseReal("1.5", &v), FieldParse::kOk);
  EXPECT_DOUBLE_EQ(v, 1.5);
  EXPECT_EQ(ParseReal("-2e-3", &v), FieldParse::kOk);
  EXPECT_DOUBLE_EQ(v, -2e-3);
  v = 7.0;
  EXPECT_EQ(ParseReal("1.5x", &v), FieldParse::kNotANumber);
  EXPECT_EQ(ParseReal("", &v), FieldParse::kNotANumber);
  EXPECT_EQ(ParseReal(" 1", &v), FieldParse::kNotANumber);
  EXPECT_EQ(ParseReal("nan", &v), FieldParse::kNonFinite);
  EXPECT_EQ(ParseReal("-inf", &v), FieldParse::kNonFinite);
  EXPECT_EQ(ParseReal("1e999", &v), FieldParse::kOutOfRange);
  EXPECT_DOUBLE_EQ(v, 7.0) << "a failed parse leaves the value alone";
}

TEST(TextFields, RealArgumentsMustLieInTheirRange) {
  double v = 3.0;
  EXPECT_TRUE(ParseRealArgument("0", 0.0, 1000.0, &v));
  EXPECT_DOUBLE_EQ(v, 0.0);
  EXPECT_TRUE(ParseRealArgument("1000", 0.0, 1000.0, &v));
  EXPECT_DOUBLE_EQ(v, 1000.0);
  v = 3.0;
  EXPECT_FALSE(ParseRealArgument("1000.5", 0.0, 1000.0, &v));
  EXPECT_FALSE(ParseRealArgument("-0.1", 0.0, 1000.0, &v));
  EXPECT_FALSE(ParseRealArgument("inf", 0.0, std::numeric_limits<double>::max(), &v));
  EXPECT_FALSE(ParseRealArgument("5m", 0.0, 1000.0, &v));
  EXPECT_DOUBLE_EQ(v, 3.0);
}

TEST(TextFields, PositiveArgumentsExcludeZeroAndNonFiniteValues) {
  double v = 3.0;
  EXPECT_TRUE(ParsePositiveArgument("0.05", &v));
  EXPECT_DOUBLE_EQ(v, 0.05);
  v = 3.0;
  for (const char* bad : {"0", "-0", "-1", "inf", "nan", "", "0.05 "}) {
    EXPECT_FALSE(ParsePositiveArgument(bad, &v)) << "'" << bad << "'";
  }
  EXPECT_DOUBLE_EQ(v, 3.0);
}

TEST(TextFields, CountArgumentsAreUnsignedIntegersInTheirRange) {
  std::uint64_t v = 9;
  EXPECT_TRUE(ParseCountArgument("0", 0, 10, &v));
  EXPECT_EQ(v, 0u);
  EXPECT_TRUE(ParseCountArgument("18446744073709551615", 0, std::numeric_limits<std::uint64_t>::max(), &v));
  EXPECT_EQ(v, std::numeric_limits<std::uint64_t>::max());
  v = 9;
  for (const char* bad : {"-1", "+1", "1.0", "1e3", "", " 1", "18446744073709551616", "abc"}) {
    EXPECT_FALSE(ParseCountArgument(bad, 0, std::numeric_limits<std::uint64_t>::max(), &v)) << "'" << bad << "'";
  }
  EXPECT_FALSE(ParseCountArgument("0", 1, 100000, &v));
  EXPECT_FALSE(ParseCountArgument("100001", 1, 100000, &v));
  EXPECT_EQ(v, 9u);
}

}  // namespace
}  // namespace sar_slam::core
