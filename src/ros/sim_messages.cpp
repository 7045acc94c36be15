#include "sar_slam/ros/sim_messages.h"

#include "sar_slam/ros/msg_conversion.h"

#include <opencv2/imgcodecs.hpp>

#include <cstring>
#include <stdexcept>

namespace sar_slam::ros_bridge {

sensor_msgs::CompressedImage ToCompressedImage(const cv::Mat& bgr, const std::string& format, double stamp,
                                               const std::string& frame_id) {
  if (bgr.empty() || bgr.type() != CV_8UC3) throw std::invalid_argument("compressed images are made from CV_8UC3 (bgr8)");
  std::vector<int> params;
  if (format == "jpeg") {
    params = {cv::IMWRITE_JPEG_QUALITY, 90};
  } else if (format == "png") {
    params = {cv::IMWRITE_PNG_COMPRESSION, 3};
  } else {
    throw std::invalid_argument("image format must be png or jpeg, not '" + format + "'");
  }
  sensor_msgs::CompressedImage msg;
  msg.header.stamp = ToRosTime(stamp);
  msg.header.frame_id = frame_id;
  msg.format = "bgr8; " + format + " compressed bgr8";
  cv::imencode(format == "jpeg" ? ".jpg" : ".png", bgr, msg.data, params);
  return msg;
}

std::optional<sensor_msgs::Image> DecompressImage(const sensor_msgs::CompressedImage& msg, std::string* error) {
  cv::Mat image;
  try {
    image = cv::imdecode(msg.data, cv::IMREAD_COLOR);
  } catch (const cv::Exception& e) {
    if (error != nullptr) *error = std::string("cannot decode: ") + e.what();
    return std::nullopt;
  }
  if (image.empty()) {
    if (error != nullptr) *error = "cannot decode " + std::to_string(msg.data.size()) + " bytes of '" + msg.format + "'";
    return std::nullopt;
  }
  sensor_msgs::Image raw;
  raw.header = msg.header;
  raw.height = static_cast<std::uint32_t>(image.rows);
  raw.width = static_cast<std::uint32_t>(image.cols);
  raw.encoding = "bgr8";
  raw.is_bigendian = 0;
  raw.step = static_cast<std::uint32_t>(image.cols * 3);
  raw.data.resize(static_cast<std::size_t>(raw.step) * raw.height);
  for (int r = 0; r < image.rows; ++r) {
    std::memcpy(&raw.data[static_cast<std::size_t>(r) * raw.step], image.ptr(r), raw.step);
  }
  return raw;
}

sensor_msgs::CameraInfo ToCameraInfo(const core::StereoCameraOptions& camera, bool right, double stamp,
                                     const std::string& frame_id) {
  sensor_msgs::CameraInfo info;
  info.header.stamp = ToRosTime(stamp);
  info.header.frame_id = frame_id;
  info.width = static_cast<std::uint32_t>(camera.width);
  info.height = static_cast<std::uint32_t>(camera.height);
  info.distortion_model = "plumb_bob";
  info.D.assign(5, 0.0);
  const Eigen::Matrix3d k = camera.Intrinsics();
  const Eigen::Matrix<double, 3, 4> p = camera.Projection(right);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) info.K[static_cast<std::size_t>(r * 3 + c)] = k(r, c);
    for (int c = 0; c < 4; ++c) info.P[static_cast<std::size_t>(r * 4 + c)] = p(r, c);
    info.R[static_cast<std::size_t>(r * 3 + r)] = 1.0;
  }
  return info;
}

Eigen::Isometry3d OpticalFrame(const Eigen::Vector3d& offset) {
  Eigen::Matrix3d r;
  // Columns: the optical x (right), y (down), z (forward) axes in the body frame.
  r << 0.0, 0.0, 1.0,  //
      -1.0, 0.0, 0.0,  //
      0.0, -1.0, 0.0;
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = r;
  t.translation() = offset;
  return t;
}

visualization_msgs::MarkerArray ObjectMarkers(const core::SceneSpec& scene, double stamp, const std::string& frame_id) {
  visualization_msgs::MarkerArray array;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const core::ObjectOfInterest& o = scene.objects[i];
    visualization_msgs::Marker m;
    m.header.stamp = ToRosTime(stamp);
    m.header.frame_id = frame_id;
    m.ns = o.object_class;
    m.id = static_cast<int>(i);
    m.type = o.shape == core::ObjectShape::kBox ? visualization_msgs::Marker::CUBE : visualization_msgs::Marker::CYLINDER;
    m.action = visualization_msgs::Marker::ADD;
    m.pose = ToRosPose(o.pose);
    m.pose.position.z = o.size.z() / 2.0;
    m.scale.x = o.size.x();
    m.scale.y = o.shape == core::ObjectShape::kBox ? o.size.y() : o.size.x();
    m.scale.z = o.size.z();
    m.color.r = static_cast<float>(o.colour[0] / 255.0);
    m.color.g = static_cast<float>(o.colour[1] / 255.0);
    m.color.b = static_cast<float>(o.colour[2] / 255.0);
    m.color.a = 1.0f;
    m.text = o.object_class + ": " + o.name;
    array.markers.push_back(m);
  }
  return array;
}

}  // namespace sar_slam::ros_bridge
