// Stereo calibration from chessboard pairs: corners found (OpenCV findChessboardCorners) and
// refined to sub-pixel accuracy (cornerSubPix), each camera calibrated on its own (Zhang 2000,
// "A flexible new technique for camera calibration"), then both jointly with the rig's rotation
// and translation (cv::stereoCalibrate, intrinsics refined from those guesses), rectified
// (cv::stereoRectify, Bouguet's method) and written as two ROS camera_info YAML files.
#pragma once

#include "sar_slam/core/common/status.h"

#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace sar_slam::core::calib {

struct StereoCalibrationInput {
  std::vector<std::string> left;   ///< image paths, pairwise with right
  std::vector<std::string> right;
  cv::Size board{9, 6};            ///< inner corners per row and per column
  double square = 0.03;            ///< side of one square, metres
};

struct CameraCalibration {
  cv::Mat camera_matrix;     ///< K, 3x3
  cv::Mat distortion;        ///< plumb_bob k1 k2 t1 t2 k3
  cv::Mat rectification;     ///< R, 3x3
  cv::Mat projection;        ///< P, 3x4
};

struct StereoCalibration {
  cv::Size image_size;
  CameraCalibration left, right;
  cv::Mat rotation, translation;  ///< right camera from left, metres
  double rms = 0.0;               ///< stereo reprojection RMS, pixels
  double baseline = 0.0;          ///< |translation|, metres
  int pairs_used = 0;
  int pairs_given = 0;
  std::vector<std::string> skipped;  ///< why each unused pair was left out
};

/// Calibrates the rig. Pairs whose board is not found in both images are skipped (listed).
/// @return the calibration, or why there is none: unequal list lengths, an unreadable image, images
///         of different sizes, fewer than 3 usable pairs.
Result<StereoCalibration> CalibrateStereo(const StereoCalibrationInput& input);

/// The ROS camera_info YAML (camera_calibration_parsers format) of one camera.
std::string CameraInfoYaml(const std::string& camera_name, const cv::Size& image_size, const CameraCalibration& camera);

/// Paths matching a shell pattern, sorted (glob(3)); empty when none match.
std::vector<std::string> GlobPaths(const std::string& pattern);

}  // namespace sar_slam::core::calib
