#include "sar_slam/core/eval/trajectory_error.h"

#include "../support/matchers.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

namespace sar_slam::core {
namespace {

// A reference driving a 2 m x 1 m rectangle twice, a pose every 0.5 m, one pose a second.
Trajectory2D Rectangle() {
  Trajectory2D t;
  double stamp = 100.0;
  for (int lap = 0; lap < 2; ++lap) {
    for (int i = 0; i < 4; ++i) t.emplace_back(stamp++, Pose2D(0.5 * i, 0.0, 0.0));
    for (int i = 0; i < 2; ++i) t.emplace_back(stamp++, Pose2D(2.0, 0.5 * i, M_PI / 2));
    for (int i = 0; i < 4; ++i) t.emplace_back(stamp++, Pose2D(2.0 - 0.5 * i, 1.0, M_PI));
    for (int i = 0; i < 2; ++i) t.emplace_back(stamp++, Pose2D(0.0, 1.0 - 0.5 * i, -M_PI / 2));
  }
  return t;
}

TEST(MatchByStamp, NearestWithinToleranceWhateverTheOrder) {
  const Trajectory2D ref = {{10.0, {}}, {11.0, {}}, {12.0, {}}, {13.0, {}}};
  // Binary-exact stamps, so the limit is tested exactly: 13.0625 is at it, 11.125 beyond it.
  Trajectory2D est = {{12.03125, Pose2D(2, 0, 0)}, {10.0, Pose2D(0, 0, 0)}, {11.125, Pose2D(1, 0, 0)}, {13.0625, Pose2D(3, 0, 0)}};
  const auto m = MatchByStamp(ref, est, 0.0625);
  ASSERT_EQ(m.size(), 3u);
  EXPECT_DOUBLE_EQ(m[0].estimate.pose.x, 0.0);
  EXPECT_DOUBLE_EQ(m[1].estimate.pose.x, 2.0);
  EXPECT_DOUBLE_EQ(m[1].reference.stamp, 12.0);
  EXPECT_DOUBLE_EQ(m[2].estimate.pose.x, 3.0);
}

TEST(AlignRigid2D, RecoversAKnownTransform) {
  std::mt19937 prng(42);
  std::uniform_real_distribution<double> coord(-5.0, 5.0);
  const Pose2D truth(1.5, -2.0, 0.7);
  std::vector<Eigen::Vector2d> ref, est;
  for (int i = 0; i < 50; ++i) {
    est.emplace_back(coord(prng), coord(prng));
    ref.push_back(truth * est.back());
  }
  EXPECT_TRUE(test::IsNearly(AlignRigid2D(ref, est), truth, 1e-12));
}

TEST(EvaluateTrajectory, RigidlyMovedCopyHasZeroError) {
  const Trajectory2D ref = Rectangle();
  Trajectory2D est;
  const Pose2D offset(10.0, -3.0, 1.0);
  for (const auto& p : ref) est.emplace_back(p.stamp, offset * p.pose);
  std::reverse(est.begin(), est.end());
  const TrajectoryError e = EvaluateTrajectory(ref, est);
  EXPECT_EQ(e.matched, ref.size());
  EXPECT_NEAR(e.ate_rmse, 0.0, 1e-12);
  EXPECT_NEAR(e.consecutive_translation.mean, 0.0, 1e-12);
  EXPECT_NEAR(e.far_translation.mean, 0.0, 1e-12);
  EXPECT_TRUE(test::IsNearly(e.alignment, offset.inverse(), 1e-12));
}

TEST(EvaluateTrajectory, OneDisplacedPoseHandComputed) {
  const Trajectory2D ref = Rectangle();  // 24 poses, path 12 m
  Trajectory2D est = ref;
  est[5].pose.y += 0.24;  // the pose at (2, 0.5) moved 0.24 m sideways, nothing else
  const TrajectoryError e = EvaluateTrajectory(ref, est, 0.05, 3.0);
  // Consecutive relations: the pairs (4,5) and (5,6) are each off by 0.24 m, the other 21 by 0.
  EXPECT_EQ(e.consecutive_translation.count, 23u);
  EXPECT_NEAR(e.consecutive_translation.mean, 2.0 * 0.24 / 23.0, 1e-12);
  // The far pairs reach 3 m of path: poses 6 apart (each step is 0.5 m), 18 pairs (i, i + 6). Only
  // (5, 11) involves pose 5: it would be the far end of a pair only for i = -1.
  EXPECT_EQ(e.far_translation.count, 18u);
  EXPECT_NEAR(e.far_translation.mean, 0.24 / 18.0, 1e-12);
  EXPECT_EQ(FormatTrajectoryError(e).substr(FormatTrajectoryError(e).rfind("RESULT")),
            "RESULT ate=" + std::string(std::to_string(e.ate_rmse)).substr(0, 6) + " rel=0.0209 far=0.0133 matched=24/24\n");
}

TEST(EvaluateTrajectory, NoMatchGivesZeroCountsAndNoFigure) {
  const TrajectoryError e = EvaluateTrajectory(Rectangle(), {{0.0, Pose2D()}});
  EXPECT_EQ(e.matched, 0u);
  EXPECT_EQ(e.reference_poses, 24u);
  const std::string report = FormatTrajectoryError(e);
  EXPECT_EQ(report.substr(report.rfind("RESULT")), "RESULT ate=nan rel=nan far=nan matched=0/24\n");
}

TEST(EvaluateTrajectory, APathShorterThanTheFarDistanceHasNoFarFigure) {
  const Trajectory2D ref = Rectangle();  // 11.5 m of path
  const TrajectoryError e = EvaluateTrajectory(ref, ref, 0.05, 20.0);
  EXPECT_EQ(e.far_translation.count, 0u);
  const std::string report = FormatTrajectoryError(e);
  EXPECT_EQ(report.substr(report.rfind("RESULT")), "RESULT ate=0.0000 rel=0.0000 far=nan matched=24/24\n");
}

// The matching takes the reference in any order; the relations follow its order as given (the
// order it was driven in, which a log's stamps can contradict), and stamps that go backwards are
// counted, so the tool can say the relations are the file's.
TEST(EvaluateTrajectory, RelationsFollowTheReferenceAsGivenAndBackwardStampsAreCounted) {
  const Trajectory2D ref = Rectangle();
  Trajectory2D est = ref;
  est[5].pose.y += 0.24;
  const TrajectoryError sorted = EvaluateTrajectory(ref, est, 0.05, 3.0);
  EXPECT_EQ(sorted.backward_reference_stamps, 0u);
  Trajectory2D shuffled = ref;
  std::mt19937 prng(3);
  std::shuffle(shuffled.begin(), shuffled.end(), prng);
  const TrajectoryError mixed = EvaluateTrajectory(shuffled, est, 0.05, 3.0);
  EXPECT_EQ(mixed.matched, sorted.matched);
  EXPECT_NEAR(mixed.ate_rmse, sorted.ate_rmse, 1e-12);
  EXPECT_GT(mixed.backward_reference_stamps, 0u);
  EXPECT_EQ(CountBackwardStamps({{1.0, {}}, {3.0, {}}, {2.0, {}}, {4.0, {}}, {0.5, {}}}), 2u);
}

TEST(EvaluateTrajectory, TheFarPathRunsAlongEveryReferencePose) {
  // The estimate lacks the two poses at the corner (2, 0): the chord between its neighbours is
  // 0.71 m where the reference drove 1 m. Along the whole reference, a pair starts at each matched
  // pose up to 8.5 m of the 11.5 m path: poses 0-17 but the missing 4 and 16, 16 pairs. Along the
  // matched poses alone the path would be 0.59 m short, and it would be 15.
  const Trajectory2D ref = Rectangle();
  Trajectory2D est;
  for (std::size_t k = 0; k < ref.size(); ++k) {
    if (k != 4 && k != 16) est.push_back(ref[k]);
  }
  const TrajectoryError e = EvaluateTrajectory(ref, est, 0.05, 3.0);
  EXPECT_EQ(e.matched, 22u);
  EXPECT_EQ(e.far_translation.count, 16u);
}

TEST(MatchByStamp, OfPosesSharingAStampTheFirstInTheFileIsMatched) {
  const Trajectory2D ref = {{10.0, {}}, {11.0, {}}};
  const Trajectory2D est = {{10.02, Pose2D(1, 0, 0)}, {10.02, Pose2D(2, 0, 0)}, {11.0, Pose2D(3, 0, 0)},
                            {11.0, Pose2D(4, 0, 0)}};
  const auto m = MatchByStamp(ref, est, 0.05);
  ASSERT_EQ(m.size(), 2u);
  EXPECT_DOUBLE_EQ(m[0].estimate.pose.x, 1.0);  // the nearest stamp is later than the reference's
  EXPECT_DOUBLE_EQ(m[1].estimate.pose.x, 3.0);  // the same stamp
  Trajectory2D later = {{9.98, Pose2D(5, 0, 0)}, {9.98, Pose2D(6, 0, 0)}};
  EXPECT_DOUBLE_EQ(MatchByStamp(ref, later, 0.05).front().estimate.pose.x, 5.0);  // earlier than it
}

TEST(CountRepeatedStamps, CountsTheSecondAndLaterOfEachStamp) {
  EXPECT_EQ(CountRepeatedStamps({{1.0, {}}, {2.0, {}}, {1.0, {}}, {1.0, {}}, {3.0, {}}}), 2u);
  EXPECT_EQ(CountRepeatedStamps(Rectangle()), 0u);
  EXPECT_EQ(CountRepeatedStamps({}), 0u);
}

}  // namespace
}  // namespace sar_slam::core
