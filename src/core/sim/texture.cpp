#include "sar_slam/core/sim/texture.h"

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <random>
#include <stdexcept>

namespace sar_slam::core {
namespace {

constexpr double kMetresPerPixel = 0.01;  // 1 cm: finer than a pixel's footprint beyond 0.5 m

// Value noise over `octaves` scales: random grids of growing size, each resized to the image with
// bicubic interpolation and added with halving weight. Gives blobs from metres down to centimetres.
cv::Mat ValueNoise(int width, int height, int coarsest_cells, int octaves, std::mt19937_64& rng) {
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  cv::Mat sum(height, width, CV_32F, cv::Scalar(0.0f));
  float weight = 1.0f;
  int cells = coarsest_cells;
  for (int o = 0; o < octaves; ++o) {
    const int gw = std::max(2, cells), gh = std::max(2, cells * height / width);
    cv::Mat grid(gh, gw, CV_32F);
    for (int r = 0; r < gh; ++r) {
      for (int c = 0; c < gw; ++c) grid.at<float>(r, c) = unit(rng);
    }
    cv::Mat up;
    cv::resize(grid, up, sum.size(), 0, 0, cv::INTER_CUBIC);
    sum += weight * up;
    weight *= 0.5f;
    cells *= 2;
  }
  return sum;
}

// Adds noise (scaled by `amplitude` grey levels) to every channel of `image`.
void AddNoise(cv::Mat& image, const cv::Mat& noise, float amplitude) {
  cv::Mat noise3;
  cv::Mat channels[] = {noise, noise, noise};
  cv::merge(channels, 3, noise3);
  cv::Mat as_float;
  image.convertTo(as_float, CV_32FC3);
  as_float += amplitude * noise3;
  as_float.convertTo(image, CV_8UC3);
}

cv::Scalar RandomColour(std::mt19937_64& rng, int lo, int hi) {
  std::uniform_int_distribution<int> c(lo, hi);
  return cv::Scalar(c(rng), c(rng), c(rng));
}

const char* const kWords[] = {"EXIT", "ROOM", "FIRE", "STAIRS", "LAB", "OFFICE", "WC", "DANGER",
                              "NORTH", "SOUTH", "HALL", "STORE", "AID", "GAS", "LIFT", "B2"};

// Posters with printed words and figures on a painted wall: the kind of distinctive, high-contrast
// detail that makes a place recognizable by its SIFT features.
void DrawPosters(cv::Mat& image, std::mt19937_64& rng, int count) {
  std::uniform_int_distribution<int> x(0, image.cols - 1), y(0, image.rows - 1), w(30, 140);
  std::uniform_int_distribution<int> word(0, static_cast<int>(std::size(kWords)) - 1), digit(0, 99), coin(0, 2);
  for (int i = 0; i < count; ++i) {
    const cv::Point p(x(rng), y(rng) / 2 + image.rows / 4);
    const cv::Size s(w(rng), w(rng) * 3 / 4);
    cv::rectangle(image, cv::Rect(p, s), RandomColour(rng, 20, 235), cv::FILLED);
    cv::rectangle(image, cv::Rect(p, s), RandomColour(rng, 0, 80), 2);
    const std::string text = std::string(kWords[word(rng)]) + " " + std::to_string(digit(rng));
    cv::putText(image, text, p + cv::Point(4, s.height / 2), cv::FONT_HERSHEY_SIMPLEX, 0.35 + 0.1 * coin(rng),
                RandomColour(rng, 0, 255), 1, cv::LINE_AA);
    if (coin(rng) == 0) {
      cv::circle(image, p + cv::Point(s.width * 3 / 4, s.height * 3 / 4), s.height / 5, RandomColour(rng, 0, 255),
                 cv::FILLED, cv::LINE_AA);
    }
  }
}

cv::Mat Bricks(std::mt19937_64& rng) {
  cv::Mat image(256, 2048, CV_8UC3, cv::Scalar(170, 180, 185));  // mortar
  std::normal_distribution<double> shade(0.0, 18.0);
  const int brick_w = 24, brick_h = 7;  // 24 x 7 cm with 1 cm joints (a metric brick course)
  for (int row = 0; row * (brick_h + 1) < image.rows; ++row) {
    const int offset = (row % 2) * (brick_w + 1) / 2;
    for (int col = -1; col * (brick_w + 1) < image.cols; ++col) {
      const double s = shade(rng);
      const cv::Scalar colour(std::clamp(60 + s, 0.0, 255.0), std::clamp(80 + s, 0.0, 255.0),
                              std::clamp(150 + 1.3 * s, 0.0, 255.0));
      cv::rectangle(image, cv::Rect(col * (brick_w + 1) + offset, row * (brick_h + 1), brick_w, brick_h), colour,
                    cv::FILLED);
    }
  }
  DrawPosters(image, rng, 40);
  AddNoise(image, ValueNoise(image.cols, image.rows, 32, 6, rng), 25.0f);
  return image;
}

cv::Mat Posters(std::mt19937_64& rng) {
  cv::Mat image(256, 2048, CV_8UC3, cv::Scalar(200, 205, 210));
  AddNoise(image, ValueNoise(image.cols, image.rows, 16, 7, rng), 40.0f);
  DrawPosters(image, rng, 120);
  AddNoise(image, ValueNoise(image.cols, image.rows, 256, 2, rng), 12.0f);
  return image;
}

cv::Mat Plaster(std::mt19937_64& rng) {
  cv::Mat image(256, 2048, CV_8UC3, cv::Scalar(150, 170, 180));
  std::uniform_int_distribution<int> x(0, 2047), y(0, 255), r(3, 40);
  // Stains, cracks and scorch marks of a damaged building.
  for (int i = 0; i < 400; ++i) {
    cv::ellipse(image, cv::Point(x(rng), y(rng)), cv::Size(r(rng), r(rng) / 2 + 1), x(rng) % 180, 0, 360,
                RandomColour(rng, 30, 220), cv::FILLED, cv::LINE_AA);
  }
  std::uniform_int_distribution<int> crack(-30, 30);
  for (int i = 0; i < 300; ++i) {
    const cv::Point from(x(rng), y(rng));
    const cv::Point to = from + cv::Point(crack(rng), crack(rng));
    cv::line(image, from, to, RandomColour(rng, 0, 90), 1, cv::LINE_AA);
  }
  AddNoise(image, ValueNoise(image.cols, image.rows, 32, 7, rng), 45.0f);
  return image;
}

cv::Mat Tiles(std::mt19937_64& rng) {
  cv::Mat image(1024, 1024, CV_8UC3, cv::Scalar(90, 90, 90));  // grout
  std::normal_distribution<double> shade(0.0, 25.0);
  const int tile = 31;  // 30 cm tiles, 1 cm grout
  for (int r = 0; r * (tile + 1) < image.rows; ++r) {
    for (int c = 0; c * (tile + 1) < image.cols; ++c) {
      const double s = shade(rng);
      const cv::Scalar colour(std::clamp(150 + s, 0.0, 255.0), std::clamp(160 + s, 0.0, 255.0),
                              std::clamp(165 + s, 0.0, 255.0));
      cv::rectangle(image, cv::Rect(c * (tile + 1), r * (tile + 1), tile, tile), colour, cv::FILLED);
    }
  }
  std::uniform_int_distribution<int> x(0, 1023), rad(2, 9);
  for (int i = 0; i < 1500; ++i) {
    cv::circle(image, cv::Point(x(rng), x(rng)), rad(rng), RandomColour(rng, 20, 230), cv::FILLED, cv::LINE_AA);
  }
  AddNoise(image, ValueNoise(image.cols, image.rows, 16, 7, rng), 35.0f);
  return image;
}

cv::Mat Rubble(std::mt19937_64& rng) {
  cv::Mat image(512, 512, CV_8UC3, cv::Scalar(110, 120, 125));
  std::uniform_int_distribution<int> x(0, 511), d(-12, 12);
  for (int i = 0; i < 2500; ++i) {
    const cv::Point c(x(rng), x(rng));
    std::vector<cv::Point> stone = {c + cv::Point(d(rng), d(rng)), c + cv::Point(d(rng), d(rng)),
                                    c + cv::Point(d(rng), d(rng)), c + cv::Point(d(rng), d(rng))};
    cv::fillConvexPoly(image, stone, RandomColour(rng, 30, 200), cv::LINE_AA);
  }
  AddNoise(image, ValueNoise(image.cols, image.rows, 16, 6, rng), 30.0f);
  return image;
}

}  // namespace

Texture::Texture(cv::Mat image, double metres_per_pixel) : image_(std::move(image)), metres_per_pixel_(metres_per_pixel) {
  if (image_.empty() || image_.type() != CV_8UC3) throw std::invalid_argument("a texture needs a non-empty CV_8UC3 image");
  if (!(metres_per_pixel_ > 0.0)) throw std::invalid_argument("a texture's metres_per_pixel must be positive");
}

cv::Vec3f Texture::Sample(double u, double v) const {
  if (image_.empty()) return {0.0f, 0.0f, 0.0f};
  // Pixel centres sit at (i + 0.5) * metres_per_pixel.
  const double px = u / metres_per_pixel_ - 0.5, py = v / metres_per_pixel_ - 0.5;
  const double fx = std::floor(px), fy = std::floor(py);
  const float ax = static_cast<float>(px - fx), ay = static_cast<float>(py - fy);
  auto wrap = [](long long i, int n) { return static_cast<int>(((i % n) + n) % n); };
  const int c0 = wrap(static_cast<long long>(fx), image_.cols), c1 = wrap(static_cast<long long>(fx) + 1, image_.cols);
  const int r0 = wrap(static_cast<long long>(fy), image_.rows), r1 = wrap(static_cast<long long>(fy) + 1, image_.rows);
  const cv::Vec3f p00 = image_.at<cv::Vec3b>(r0, c0), p01 = image_.at<cv::Vec3b>(r0, c1);
  const cv::Vec3f p10 = image_.at<cv::Vec3b>(r1, c0), p11 = image_.at<cv::Vec3b>(r1, c1);
  return (1.0f - ay) * ((1.0f - ax) * p00 + ax * p01) + ay * ((1.0f - ax) * p10 + ax * p11);
}

const std::vector<std::string>& TextureKinds() {
  static const std::vector<std::string> kinds = {"bricks", "posters", "plaster", "tiles", "rubble"};
  return kinds;
}

Result<Texture> MakeTexture(const std::string& kind, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  cv::Mat image;
  if (kind == "bricks") image = Bricks(rng);
  else if (kind == "posters") image = Posters(rng);
  else if (kind == "plaster") image = Plaster(rng);
  else if (kind == "tiles") image = Tiles(rng);
  else if (kind == "rubble") image = Rubble(rng);
  if (image.empty()) {
    std::string known;
    for (const std::string& k : TextureKinds()) known += (known.empty() ? "" : ", ") + k;
    return Status::Error("unknown texture '" + kind + "' (known: " + known + ")");
  }
  return Texture(image, kMetresPerPixel);
}

}  // namespace sar_slam::core
