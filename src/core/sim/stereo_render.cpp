#include "sar_slam/core/sim/stereo_render.h"

#include <algorithm>
#include <cmath>

namespace sar_slam::core {
namespace {

// A fixed light direction in the world: faces facing it are brighter. Being world-fixed (not
// view-dependent) it gives a surface the same brightness in both cameras, as a matte surface has.
const Eigen::Vector2d kLight = Eigen::Vector2d(0.6, 0.8);

cv::Vec3f MaterialColour(const SimWorld& world, int material, double u, double v) {
  if (material < 0 || material >= static_cast<int>(world.materials().size())) return {128.0f, 128.0f, 128.0f};
  const Material& m = world.materials()[static_cast<std::size_t>(material)];
  if (m.texture < 0) return m.colour;
  return world.textures()[static_cast<std::size_t>(m.texture)].Sample(u, v);
}

}  // namespace

const OptionSchema<StereoCameraOptions>& StereoCameraOptions::Schema() {
  using O = StereoCameraOptions;
  static const OptionSchema<O> schema =
      OptionSchema<O>()
          .Int("width", &O::width, Range::Closed(16, 4096), "image width, pixels")
          .Int("height", &O::height, Range::Closed(16, 4096), "image height, pixels")
          .Double("horizontal_fov_deg", &O::horizontal_fov_deg, Range::Open(1.0, 170.0), "horizontal field of view, degrees")
          .Double("baseline", &O::baseline, Range::OpenClosed(0.0, 2.0), "distance between the optical centres, m")
          // mount_height is not a parameter: the simulator sets it from the robot profile.
          .Double("exposure", &O::exposure, Range::OpenClosed(0.0, 10.0), "gain on the rendered brightness")
          .Double("noise_sigma", &O::noise_sigma, Range::Closed(0.0, 100.0), "Gaussian pixel noise, grey levels")
          .Double("max_range", &O::max_range, Range::OpenClosed(0.0, 1000.0), "farthest surface drawn, m");
  return schema;
}

double StereoCameraOptions::focal() const {
  return (width / 2.0) / std::tan(horizontal_fov_deg * M_PI / 360.0);
}

Eigen::Matrix3d StereoCameraOptions::Intrinsics() const {
  Eigen::Matrix3d k;
  k << focal(), 0.0, cx(), 0.0, focal(), cy(), 0.0, 0.0, 1.0;
  return k;
}

Eigen::Matrix<double, 3, 4> StereoCameraOptions::Projection(bool right) const {
  Eigen::Matrix<double, 3, 4> p = Eigen::Matrix<double, 3, 4>::Zero();
  p.block<3, 3>(0, 0) = Intrinsics();
  if (right) p(0, 3) = -focal() * baseline;
  return p;
}

Pose2D RightCameraPose(const Pose2D& left_camera, double baseline) {
  // The optical x axis (image right) points to the camera's right: -y of its planar pose.
  return left_camera * Pose2D(0.0, -baseline, 0.0);
}

cv::Mat RenderView(const SimWorld& world, const Pose2D& camera, const StereoCameraOptions& options,
                   std::mt19937_64* rng) {
  cv::Mat image(options.height, options.width, CV_8UC3);
  const double f = options.focal(), cx = options.cx(), cy = options.cy();
  const double h_cam = options.mount_height, h_top = world.wall_height;
  const Eigen::Vector2d origin = camera.translation();
  const Eigen::Vector2d forward(std::cos(camera.theta), std::sin(camera.theta));
  const Eigen::Vector2d right(std::sin(camera.theta), -std::cos(camera.theta));
  std::normal_distribution<float> noise(0.0f, static_cast<float>(options.noise_sigma));
  const bool add_noise = rng != nullptr && options.noise_sigma > 0.0;
  std::vector<cv::Vec3f> column(static_cast<std::size_t>(options.height));
  for (int u = 0; u < options.width; ++u) {
    const double xn = (u - cx) / f;
    // The column's rays all lie in the vertical plane through this horizontal direction; a point
    // at horizontal distance t along it is at depth t / sqrt(1 + xn²) in front of the camera.
    const Eigen::Vector2d dir = (forward + xn * right).normalized();
    const double stretch = std::sqrt(1.0 + xn * xn);
    const std::vector<WorldHit> hits = world.CastAll(origin, std::atan2(dir.y(), dir.x()), options.max_range);
    for (int v = 0; v < options.height; ++v) {
      const double yn = (v - cy) / f;  // image y points down
      cv::Vec3f colour(40.0f, 40.0f, 40.0f);
      bool resolved = false;
      for (const WorldHit& h : hits) {
        const double depth = h.range / stretch;
        const double z = h_cam - yn * depth;
        if (z < 0.0 || z > h_top) break;  // the floor or the ceiling came first
        if (z <= h.height) {
          const double shade = 0.7 + 0.3 * std::abs(h.normal.dot(kLight));
          // Texture rows run down from the top of the wall, so printed text reads upright.
          colour = shade * MaterialColour(world, h.material, h.u, h_top - z);
          resolved = true;
          break;
        }
      }
      if (!resolved && std::abs(yn) > 1e-12) {
        // Floor (yn > 0) at depth h_cam / yn, ceiling (yn < 0) at depth (h_top - h_cam) / -yn.
        const bool floor = yn > 0.0;
        const double depth = floor ? h_cam / yn : (h_top - h_cam) / -yn;
        if (depth * stretch < options.max_range) {
          const Eigen::Vector2d p = origin + depth * (forward + xn * right);
          colour = MaterialColour(world, floor ? world.floor_material : world.ceiling_material, p.x(), p.y()) *
                   (floor ? 0.9f : 0.8f);
        }
      }
      column[static_cast<std::size_t>(v)] = colour;
    }
    for (int v = 0; v < options.height; ++v) {
      cv::Vec3b& px = image.at<cv::Vec3b>(v, u);
      for (int c = 0; c < 3; ++c) {
        float value = static_cast<float>(options.exposure) * column[static_cast<std::size_t>(v)][c];
        if (add_noise) value += noise(*rng);
        px[c] = cv::saturate_cast<unsigned char>(value);
      }
    }
  }
  return image;
}

StereoPair RenderStereo(const SimWorld& world, const Pose2D& left_camera, const StereoCameraOptions& options,
                        std::mt19937_64* rng) {
  StereoPair pair;
  pair.left = RenderView(world, left_camera, options, rng);
  pair.right = RenderView(world, RightCameraPose(left_camera, options.baseline), options, rng);
  return pair;
}

}  // namespace sar_slam::core
