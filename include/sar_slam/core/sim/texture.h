// Procedural textures for the simulator's walls, floor and ceiling. A camera-based front end
// (SIFT landmarks, Lowe 2004; SGBM stereo, Hirschmüller 2008) needs surfaces with texture at many
// scales; plain coloured walls give neither features nor disparity. The patterns are made here from
// a seed (no image files): brick courses, posters with printed text, noisy plaster, floor tiles.
#pragma once

#include "sar_slam/core/common/status.h"

#include <opencv2/core.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace sar_slam::core {

/// A colour image mapped onto a surface: pixel (col, row) covers metres [col, col+1) * metres_per_pixel
/// along the surface and [row, row+1) * metres_per_pixel across it (height above the floor for a wall,
/// world y for the floor). Sampling wraps around, so a texture tiles.
class Texture {
 public:
  Texture() = default;
  /// @param image             CV_8UC3 (BGR), non-empty.
  /// @param metres_per_pixel  > 0. @throws std::invalid_argument otherwise.
  Texture(cv::Mat image, double metres_per_pixel);

  /// Bilinear colour (B, G, R in 0..255) at surface coordinates (u, v) in metres.
  cv::Vec3f Sample(double u, double v) const;

  const cv::Mat& image() const { return image_; }
  double metres_per_pixel() const { return metres_per_pixel_; }

 private:
  cv::Mat image_;
  double metres_per_pixel_ = 0.01;
};

/// The names MakeTexture knows: "bricks", "posters", "plaster", "tiles", "rubble".
const std::vector<std::string>& TextureKinds();

/// Builds texture `kind` from `seed` (the same kind and seed give the same pixels).
/// @return the texture, or an error naming the unknown kind and listing the known ones.
Result<Texture> MakeTexture(const std::string& kind, std::uint64_t seed);

}  // namespace sar_slam::core
