#include "sar_slam/core/calib/stereo_calibration.h"

#include <glob.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <iomanip>
#include <sstream>

namespace sar_slam::core::calib {
namespace {

// Corners of the board in one image, refined to sub-pixel accuracy; empty when not found.
std::vector<cv::Point2f> FindCorners(const cv::Mat& gray, const cv::Size& board) {
  std::vector<cv::Point2f> corners;
  const int flags = cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE;
  if (!cv::findChessboardCorners(gray, board, corners, flags)) return {};
  cv::cornerSubPix(gray, corners, cv::Size(11, 11), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 100, 1e-4));
  return corners;
}

void Matrix(std::ostringstream& out, const char* name, const cv::Mat& m) {
  out << name << ":\n  rows: " << m.rows << "\n  cols: " << m.cols << "\n  data: [";
  for (int r = 0; r < m.rows; ++r) {
    for (int c = 0; c < m.cols; ++c) out << (r || c ? ", " : "") << m.at<double>(r, c);
  }
  out << "]\n";
}

}  // namespace

std::vector<std::string> GlobPaths(const std::string& pattern) {
  glob_t found{};
  std::vector<std::string> paths;
  if (::glob(pattern.c_str(), 0, nullptr, &found) == 0) {
    for (std::size_t i = 0; i < found.gl_pathc; ++i) paths.emplace_back(found.gl_pathv[i]);
  }
  ::globfree(&found);
  return paths;  // glob(3) sorts unless GLOB_NOSORT
}

Result<StereoCalibration> CalibrateStereo(const StereoCalibrationInput& input) {
  if (input.left.size() != input.right.size()) {
    return Status::Error(std::to_string(input.left.size()) + " left images but " + std::to_string(input.right.size()) +
                         " right images: the patterns must match one image per side for each pair");
  }
  StereoCalibration result;
  result.pairs_given = static_cast<int>(input.left.size());
  std::vector<std::vector<cv::Point3f>> object_points;
  std::vector<std::vector<cv::Point2f>> left_points, right_points;
  std::vector<cv::Point3f> board;
  for (int j = 0; j < input.board.height; ++j) {
    for (int i = 0; i < input.board.width; ++i) {
      board.emplace_back(static_cast<float>(i * input.square), static_cast<float>(j * input.square), 0.0f);
    }
  }
  for (std::size_t k = 0; k < input.left.size(); ++k) {
    const cv::Mat left = cv::imread(input.left[k], cv::IMREAD_GRAYSCALE);
    const cv::Mat right = cv::imread(input.right[k], cv::IMREAD_GRAYSCALE);
    if (left.empty()) return Status::Error("cannot read image " + input.left[k]);
    if (right.empty()) return Status::Error("cannot read image " + input.right[k]);
    if (left.size() != right.size() || (!result.image_size.empty() && left.size() != result.image_size)) {
      return Status::Error("image " + input.left[k] + " or " + input.right[k] + " differs in size from the others");
    }
    result.image_size = left.size();
    std::vector<cv::Point2f> lc = FindCorners(left, input.board);
    std::vector<cv::Point2f> rc = FindCorners(right, input.board);
    if (lc.empty() || rc.empty()) {
      result.skipped.push_back("pair " + std::to_string(k) + ": no " + std::to_string(input.board.width) + "x" +
                               std::to_string(input.board.height) + " board found in " +
                               (lc.empty() ? input.left[k] : input.right[k]));
      continue;
    }
    object_points.push_back(board);
    left_points.push_back(std::move(lc));
    right_points.push_back(std::move(rc));
  }
  result.pairs_used = static_cast<int>(object_points.size());
  if (result.pairs_used < 3) {
    Status status = Status::Error("only " + std::to_string(result.pairs_used) + " of " +
                                  std::to_string(result.pairs_given) + " pairs show the board in both images; need 3");
    for (const std::string& why : result.skipped) status.Add(why);
    return status;
  }
  std::vector<cv::Mat> rvecs, tvecs;
  cv::Mat k1, d1, k2, d2;
  cv::calibrateCamera(object_points, left_points, result.image_size, k1, d1, rvecs, tvecs);
  cv::calibrateCamera(object_points, right_points, result.image_size, k2, d2, rvecs, tvecs);
  cv::Mat essential, fundamental;
  result.rms = cv::stereoCalibrate(object_points, left_points, right_points, k1, d1, k2, d2, result.image_size,
                                   result.rotation, result.translation, essential, fundamental,
                                   cv::CALIB_USE_INTRINSIC_GUESS,
                                   cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 200, 1e-9));
  result.baseline = cv::norm(result.translation);
  cv::Mat r1, r2, p1, p2, q;
  cv::stereoRectify(k1, d1, k2, d2, result.image_size, result.rotation, result.translation, r1, r2, p1, p2, q,
                    cv::CALIB_ZERO_DISPARITY, 0.0);
  result.left = {k1, d1, r1, p1};
  result.right = {k2, d2, r2, p2};
  return result;
}

std::string CameraInfoYaml(const std::string& camera_name, const cv::Size& image_size, const CameraCalibration& camera) {
  std::ostringstream out;
  out << std::setprecision(17);
  out << "image_width: " << image_size.width << "\nimage_height: " << image_size.height << "\ncamera_name: "
      << camera_name << "\n";
  Matrix(out, "camera_matrix", camera.camera_matrix);
  out << "distortion_model: plumb_bob\n";
  cv::Mat d = cv::Mat::zeros(1, 5, CV_64F);
  for (int i = 0; i < std::min<int>(5, static_cast<int>(camera.distortion.total())); ++i) {
    d.at<double>(0, i) = camera.distortion.at<double>(i);
  }
  Matrix(out, "distortion_coefficients", d);
  Matrix(out, "rectification_matrix", camera.rectification);
  Matrix(out, "projection_matrix", camera.projection);
  return out.str();
}

}  // namespace sar_slam::core::calib
