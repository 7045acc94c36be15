// A rectified stereo pair rendered from the simulator's world by ray casting. Both cameras look
// horizontally (zero pitch and roll), side by side along their x axis, with identical pinhole
// intrinsics, so the pair is already rectified: a point at depth Z appears in both images on the
// same row, shifted by the disparity fx * baseline / Z (Hartley & Zisserman, Multiple View
// Geometry, 9.3). Each image column is one horizontal ray through the world; every pixel of the
// column is resolved along it: the first face or cylinder whose height range contains the pixel's
// ray at that depth, else the floor or the ceiling.
#pragma once

#include "sar_slam/core/common/params.h"
#include "sar_slam/core/geometry/pose2d.h"
#include "sar_slam/core/sim/sim_world.h"

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <random>

namespace sar_slam::core {

struct StereoCameraOptions {
  int width = 640;                 ///< pixels
  int height = 480;                ///< pixels
  double horizontal_fov_deg = 66.0;
  double baseline = 0.12;          ///< m, left to right optical centre
  double mount_height = 0.5;       ///< optical centres above the floor, m (set from the robot, not a parameter)
  double exposure = 1.0;           ///< gain applied to the rendered radiance
  double noise_sigma = 2.0;        ///< Gaussian pixel noise, grey levels (0: none)
  double max_range = 100.0;        ///< m; farther surfaces are not drawn

  static const OptionSchema<StereoCameraOptions>& Schema();
  Status Validate() const { return Schema().Validate(*this); }

  /// fx = fy = (width / 2) / tan(fov / 2): square pixels.
  double focal() const;
  /// The principal point at the image centre, (width - 1) / 2 and (height - 1) / 2, in the
  /// convention where integer pixel coordinates are pixel centres (OpenCV, ROS CameraInfo).
  double cx() const { return (width - 1) / 2.0; }
  double cy() const { return (height - 1) / 2.0; }
  /// K of either camera.
  Eigen::Matrix3d Intrinsics() const;
  /// The rectified 3x4 projection of the left (right = false) or right camera, in the left
  /// camera's frame: [fx 0 cx Tx; 0 fy cy 0; 0 0 1 0] with Tx = 0 for the left and -fx * baseline
  /// for the right (sensor_msgs/CameraInfo's P).
  Eigen::Matrix<double, 3, 4> Projection(bool right) const;
};

struct StereoPair {
  cv::Mat left;   ///< CV_8UC3, BGR
  cv::Mat right;
};

/// Renders both images.
/// @param left_camera  the left camera's optical centre (x, y) and viewing direction theta in the world.
/// @param rng          pixel noise; null renders without noise.
StereoPair RenderStereo(const SimWorld& world, const Pose2D& left_camera, const StereoCameraOptions& options,
                        std::mt19937_64* rng);

/// Renders one image from `camera` (what RenderStereo does for each camera).
cv::Mat RenderView(const SimWorld& world, const Pose2D& camera, const StereoCameraOptions& options,
                   std::mt19937_64* rng);

/// The pose of the right camera given the left one: `baseline` metres to the left camera's right.
Pose2D RightCameraPose(const Pose2D& left_camera, double baseline);

}  // namespace sar_slam::core
