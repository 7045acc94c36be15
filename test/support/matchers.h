// Domain matchers whose failure message prints the actual and the expected value.
#pragma once

#include "sar_slam/core/geometry/pose2d.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

namespace sar_slam::test {

/// EXPECT_TRUE(IsNearly(actual, expected, tol)): positions within tol (m) and angle within tol (rad).
inline ::testing::AssertionResult IsNearly(const core::Pose2D& actual, const core::Pose2D& expected,
                                           double tol) {
  const double dpos = std::hypot(actual.x - expected.x, actual.y - expected.y);
  const double dang = std::abs(core::AngleDiff(actual.theta, expected.theta));
  if (dpos <= tol && dang <= tol) return ::testing::AssertionSuccess();
  std::ostringstream msg;
  msg << "pose " << actual << " is not within " << tol << " of " << expected << " (position off by "
      << dpos << ", angle by " << dang << ")";
  return ::testing::AssertionFailure() << msg.str();
}

}  // namespace sar_slam::test
