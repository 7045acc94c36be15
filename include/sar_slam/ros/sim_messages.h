// Messages of the simulator's camera and ground truth: compressed images (Debian 12 has no
// compressed_image_transport, so the recorder encodes sensor_msgs/CompressedImage itself the way
// that plugin does: format "bgr8; png compressed bgr8" / "bgr8; jpeg compressed bgr8"),
// CameraInfo of the rectified pair, the stereo rig's static transforms, and the true objects.
#pragma once

#include "sar_slam/core/sim/scene.h"
#include "sar_slam/core/sim/stereo_render.h"

#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <visualization_msgs/MarkerArray.h>

#include <optional>
#include <string>
#include <vector>

namespace sar_slam::ros_bridge {

/// Encodes a CV_8UC3 BGR image. @param format "png" or "jpeg" (quality 90).
/// @throws std::invalid_argument for another format or an image of another type.
sensor_msgs::CompressedImage ToCompressedImage(const cv::Mat& bgr, const std::string& format, double stamp,
                                               const std::string& frame_id);

/// Decodes a CompressedImage into a raw bgr8 Image (same header).
/// @return nullopt, with *error saying why, when the data does not decode.
std::optional<sensor_msgs::Image> DecompressImage(const sensor_msgs::CompressedImage& msg, std::string* error);

/// CameraInfo of the left (right = false) or right camera of the rectified pair: plumb_bob with no
/// distortion, R = identity, K and P from StereoCameraOptions (P of the right camera has
/// Tx = -fx * baseline, image_pipeline's convention).
sensor_msgs::CameraInfo ToCameraInfo(const core::StereoCameraOptions& camera, bool right, double stamp,
                                     const std::string& frame_id);

/// An optical frame (REP-103: z forward, x right, y down) at `offset` in a body frame (x forward,
/// y left, z up).
Eigen::Isometry3d OpticalFrame(const Eigen::Vector3d& offset);

/// One marker per object of interest (cube or cylinder in its colour, text label with class and
/// name), in `frame_id`; marker ids are object indices.
visualization_msgs::MarkerArray ObjectMarkers(const core::SceneSpec& scene, double stamp, const std::string& frame_id);

}  // namespace sar_slam::ros_bridge
