#include "sar_slam/core/sim/stereo_render.h"

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace sar_slam::core {
namespace {

// A textured wall facing the camera at x = distance, with a floor and a ceiling.
SimWorld WallAt(double distance) {
  SimWorld world;
  world.wall_height = 2.5;
  const int posters = world.AddTexturedMaterial(MakeTexture("posters", 3).value());
  world.floor_material = world.AddTexturedMaterial(MakeTexture("tiles", 4).value());
  world.ceiling_material = world.AddTexturedMaterial(MakeTexture("plaster", 5).value());
  Face wall;
  wall.segment = {{distance, -20.0}, {distance, 20.0}};
  wall.height = 2.5;
  wall.material = posters;
  world.AddFace(wall);
  return world;
}

TEST(StereoCameraOptions, ProjectionMatricesOfTheRectifiedPair) {
  StereoCameraOptions o;
  EXPECT_TRUE(o.Validate().ok());
  const double f = 320.0 / std::tan(33.0 * M_PI / 180.0);
  EXPECT_NEAR(o.focal(), f, 1e-9);
  const Eigen::Matrix<double, 3, 4> left = o.Projection(false), right = o.Projection(true);
  EXPECT_DOUBLE_EQ(left(0, 2), 319.5);
  EXPECT_DOUBLE_EQ(left(1, 2), 239.5);
  EXPECT_DOUBLE_EQ(left(0, 3), 0.0);
  EXPECT_NEAR(right(0, 3), -f * 0.12, 1e-9);
  // A point 2 m ahead, 0.3 m to the right of the left camera: disparity f B / Z between the images.
  const Eigen::Vector4d point(0.3, -0.1, 2.0, 1.0);
  const Eigen::Vector3d pl = left * point, pr = right * point;
  EXPECT_NEAR(pl.x() / pl.z() - pr.x() / pr.z(), f * 0.12 / 2.0, 1e-9);
  o.baseline = -1.0;
  EXPECT_FALSE(o.Validate().ok());
}

TEST(RenderStereo, SgbmRecoversTheWallDepthWithinTwoPercent) {
  StereoCameraOptions o;
  const double f = o.focal();
  for (double distance : {1.0, 2.0, 3.0, 4.0}) {
    const SimWorld world = WallAt(distance);
    std::mt19937_64 rng(9);
    const StereoPair pair = RenderStereo(world, Pose2D(0.0, 0.0, 0.0), o, &rng);
    cv::Mat left, right;
    cv::cvtColor(pair.left, left, cv::COLOR_BGR2GRAY);
    cv::cvtColor(pair.right, right, cv::COLOR_BGR2GRAY);
    const int block = 7;
    auto sgbm = cv::StereoSGBM::create(0, 128, block, 8 * block * block, 32 * block * block, 1, 0, 10, 100, 2,
                                       cv::StereoSGBM::MODE_SGBM);
    cv::Mat disparity;
    sgbm->compute(left, right, disparity);  // CV_16S, 1/16 pixel
    // The wall fills the centre of the image at every distance: rows within 0.4 m of the camera's
    // height, columns clear of the left border where the right image has no match.
    const int rows = static_cast<int>(std::min(200.0, 0.4 * f / distance));
    std::vector<double> depths;
    for (int v = 240 - rows; v < 240 + rows; ++v) {
      for (int u = 160; u < 600; ++u) {
        const short d = disparity.at<short>(v, u);
        if (d > 0) depths.push_back(f * o.baseline / (d / 16.0));
      }
    }
    ASSERT_GT(depths.size(), 10000u) << distance;
    std::sort(depths.begin(), depths.end());
    const double median = depths[depths.size() / 2];
    EXPECT_NEAR(median, distance, 0.02 * distance) << "median SGBM depth at " << distance << " m";
    const auto within = std::count_if(depths.begin(), depths.end(),
                                      [&](double z) { return std::abs(z - distance) <= 0.02 * distance; });
    // Most of the wall, not only its median: large flat poster areas leave some pixels ambiguous.
    EXPECT_GT(static_cast<double>(within) / depths.size(), 0.85) << distance;
    std::printf("SGBM at %.1f m: median depth %.4f m, %.1f %% of %zu pixels within 2 %%\n", distance, median,
                100.0 * within / depths.size(), depths.size());
  }
}

TEST(RenderStereo, FloorCeilingAndSeededNoise) {
  StereoCameraOptions o;
  o.noise_sigma = 0.0;
  const SimWorld world = WallAt(3.0);
  const StereoPair a = RenderStereo(world, Pose2D(), o, nullptr);
  ASSERT_EQ(a.left.rows, 480);
  ASSERT_EQ(a.left.cols, 640);
  EXPECT_EQ(a.left.type(), CV_8UC3);
  o.noise_sigma = 3.0;
  std::mt19937_64 r1(4), r2(4);
  const StereoPair b = RenderStereo(world, Pose2D(), o, &r1), c = RenderStereo(world, Pose2D(), o, &r2);
  EXPECT_EQ(cv::norm(b.left, c.left, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a.left, b.left, cv::NORM_INF), 0.0);
  // The right camera sits 0.12 m to the right: a wall point seen at column u on the left is at
  // u - f B / Z on the right, on the same row.
  EXPECT_NEAR(RightCameraPose(Pose2D(1.0, 2.0, M_PI / 2.0), 0.12).x, 1.12, 1e-12);
}

}  // namespace
}  // namespace sar_slam::core
