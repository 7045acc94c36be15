// Stereo sources: folder pairing and its refusals, and the camera path (cv::VideoCapture) fed
// with MJPEG video files written from the shared rtabmap_rect pairs, for two cameras and for one
// side-by-side camera.
#include "sar_slam/core/drivers/stereo_source.h"

#include "../support/datasets.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace sar_slam::core::drivers {
namespace {

namespace fs = std::filesystem;

std::string Scratch(const std::string& name) {
  const std::string dir = "/tmp/sar_slam_stereo_source_test_" + std::to_string(::getpid());
  fs::create_directories(dir);
  return dir + "/" + name;
}

TEST(FolderStereoSource, PairsByNameInNaturalOrderAndLoops) {
  const std::string left = Scratch("left"), right = Scratch("right");
  fs::create_directories(left);
  fs::create_directories(right);
  const cv::Mat image(4, 6, CV_8UC3, cv::Scalar(10, 20, 30));
  for (const char* name : {"10.png", "9.png", "100.png"}) {
    cv::imwrite(left + "/" + name, image);
    cv::imwrite(right + "/" + name, image);
  }
  std::ofstream(left + "/notes.txt") << "not an image";
  FolderStereoSource source(left, right, true);
  ASSERT_TRUE(source.Open().ok());
  EXPECT_EQ(source.pairs(), 3u);
  std::vector<std::string> names;
  for (int i = 0; i < 4; ++i) names.push_back(source.Grab().value().name);
  EXPECT_EQ(names, (std::vector<std::string>{"9.png", "10.png", "100.png", "9.png"}));
  FolderStereoSource once(left, right, false);
  ASSERT_TRUE(once.Open().ok());
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(once.Grab().ok());
  EXPECT_NE(once.Grab().error().find("end of folders"), std::string::npos);
  cv::imwrite(left + "/11.png", image);
  const Status unmatched = FolderStereoSource(left, right, true).Open();
  EXPECT_NE(unmatched.message().find("left image 11.png has no partner in " + right), std::string::npos);
  EXPECT_NE(FolderStereoSource("/nonexistent/l", right, true).Open().message().find("does not exist"), std::string::npos);
  fs::remove_all(fs::path(left).parent_path());
}

// Writes the frames as an MJPEG AVI (OpenCV's built-in encoder, no codec library needed).
bool WriteVideo(const std::string& path, const std::vector<cv::Mat>& frames) {
  cv::VideoWriter writer(path, cv::CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10.0,
                         frames.front().size());
  if (!writer.isOpened()) return false;
  for (const cv::Mat& f : frames) writer.write(f);
  return true;
}

TEST(CaptureStereoSource, TwoCamerasAndASideBySideCameraFromVideoFiles) {
  SAR_SLAM_REQUIRE_DATASET(left50, "stereo/rtabmap_rect/left/50.jpg");
  const std::string data = fs::path(left50).parent_path().parent_path().string();
  const cv::Mat l = cv::imread(data + "/left/50.jpg"), r = cv::imread(data + "/right/50.jpg");
  cv::Mat both;
  cv::hconcat(l, r, both);
  const std::string lv = Scratch("left.avi"), rv = Scratch("right.avi"), sv = Scratch("sbs.avi");
  ASSERT_TRUE(WriteVideo(lv, {l, l, l}) && WriteVideo(rv, {r, r, r}) && WriteVideo(sv, {both, both}));

  StereoDriverOptions options;
  options.source = "devices";
  options.left = lv;
  options.right = rv;
  const std::unique_ptr<StereoSource> cameras = MakeStereoSource(options);
  ASSERT_TRUE(cameras->Open().ok());
  const Result<StereoFrame> pair = cameras->Grab();
  ASSERT_TRUE(pair.ok()) << pair.error();
  EXPECT_EQ(pair.value().left.size(), l.size());
  // MJPEG is lossy: the frames are the images up to compression noise.
  EXPECT_LT(cv::norm(pair.value().left, l, cv::NORM_L1) / l.total() / 3, 3.0);
  EXPECT_LT(cv::norm(pair.value().right, r, cv::NORM_L1) / r.total() / 3, 3.0);
  EXPECT_GE(pair.value().skew, 0.0);
  EXPECT_LT(pair.value().skew, 0.05);
  std::printf("RESULT stereo_capture skew_ms=%.3f\n", pair.value().skew * 1000.0);

  options.source = "side_by_side";
  options.left = sv;
  options.right = "";
  const std::unique_ptr<StereoSource> split = MakeStereoSource(options);
  ASSERT_TRUE(split->Open().ok());
  const Result<StereoFrame> halves = split->Grab();
  ASSERT_TRUE(halves.ok()) << halves.error();
  EXPECT_EQ(halves.value().left.size(), l.size());
  EXPECT_LT(cv::norm(halves.value().right, r, cv::NORM_L1) / r.total() / 3, 3.0);

  options.left = "/nonexistent/video0";
  EXPECT_NE(MakeStereoSource(options)->Open().message().find("cannot open camera /nonexistent/video0"), std::string::npos);
  fs::remove_all(fs::path(lv).parent_path());
}

}  // namespace
}  // namespace sar_slam::core::drivers
