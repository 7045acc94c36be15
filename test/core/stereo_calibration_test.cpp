// Stereo calibration on the real chessboard pairs Debian ships in mrpt-common
// (/usr/share/mrpt/datasets/stereo-calib: 4 pairs, 1024 x 768, 9 x 6 inner corners). The square
// size is not published; 0.03 m is assumed, so the baseline is in those units.
#include "sar_slam/core/calib/stereo_calibration.h"
#include "sar_slam/core/common/params.h"

#include "../support/datasets.h"

#include <gtest/gtest.h>

#include <fstream>

namespace sar_slam::core::calib {
namespace {

constexpr char kPairs[] = "/usr/share/mrpt/datasets/stereo-calib";

TEST(StereoCalibration, MrptPairsReprojectWithinAThirdOfAPixel) {
  if (!std::ifstream(std::string(kPairs) + "/0_left.jpg").good()) {
    if (test::RunningInCi()) FAIL() << kPairs << " is missing: install mrpt-common (scripts/install_deps.sh)";
    GTEST_SKIP() << kPairs << " is missing: install mrpt-common";
  }
  StereoCalibrationInput input;
  input.left = GlobPaths(std::string(kPairs) + "/*_left.jpg");
  input.right = GlobPaths(std::string(kPairs) + "/*_right.jpg");
  ASSERT_EQ(input.left.size(), 4u);
  input.board = {9, 6};
  input.square = 0.03;
  const Result<StereoCalibration> result = CalibrateStereo(input);
  ASSERT_TRUE(result.ok()) << result.error();
  const StereoCalibration& c = result.value();
  EXPECT_EQ(c.pairs_used, 4);
  EXPECT_EQ(c.pairs_given, 4);
  EXPECT_LE(c.rms, 0.3);
  EXPECT_GT(c.baseline, 0.0);
  EXPECT_EQ(c.image_size, cv::Size(1024, 768));
  // Rectified: both projections share fx and the right one carries -fx * baseline.
  EXPECT_DOUBLE_EQ(c.left.projection.at<double>(0, 0), c.right.projection.at<double>(0, 0));
  EXPECT_NEAR(-c.right.projection.at<double>(0, 3) / c.right.projection.at<double>(0, 0), c.baseline, 1e-6 * c.baseline + 1e-9);
  // The YAML is a camera_info file: the keys camera_calibration_parsers reads.
  const Result<ParamMap> yaml = ParamMapFromYaml(CameraInfoYaml("left", c.image_size, c.left), "left.yaml");
  ASSERT_TRUE(yaml.ok()) << yaml.error();
  for (const char* key : {"image_width", "image_height", "camera_name", "camera_matrix/data", "distortion_model",
                          "distortion_coefficients/data", "rectification_matrix/data", "projection_matrix/data"}) {
    EXPECT_TRUE(yaml.value().Contains(key)) << key;
  }
  std::printf("RESULT stereo_calibrate rms=%.4f baseline=%.5f pairs=%d/%d\n", c.rms, c.baseline, c.pairs_used, c.pairs_given);
}

TEST(StereoCalibration, UnequalListsAndUnreadableImagesAreNamed) {
  StereoCalibrationInput input;
  input.left = {"/nonexistent/a.png", "/nonexistent/b.png"};
  input.right = {"/nonexistent/c.png"};
  EXPECT_NE(CalibrateStereo(input).error().find("2 left images but 1 right images"), std::string::npos);
  input.right.push_back("/nonexistent/d.png");
  EXPECT_EQ(CalibrateStereo(input).error(), "cannot read image /nonexistent/a.png");
}

}  // namespace
}  // namespace sar_slam::core::calib
