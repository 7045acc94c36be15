#include "sar_slam/core/grid/map_io.h"

#include <opencv2/imgcodecs.hpp>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace sar_slam::core {

namespace {

// map_saver's pixel values.
constexpr unsigned char kPixelOccupied = 0;
constexpr unsigned char kPixelFree = 254;
constexpr unsigned char kPixelUnknown = 205;
constexpr unsigned char kPixelRawUnknown = 255;

std::string Folder(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? "." : path.substr(0, slash);
}

std::string FileName(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

template <typename T>
T Required(const YAML::Node& root, const std::string& key, const std::string& file) {
  const YAML::Node node = root[key];
  if (!node) throw MapIoError(file + ": missing field '" + key + "'");
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    throw MapIoError(file + ": field '" + key + "' has the wrong type ('" + YAML::Dump(node) + "')");
  }
}

void ValidateMap(const MapData& map) {
  if (map.width <= 0 || map.height <= 0) throw MapIoError("cannot save an empty map");
  if (map.cells.size() != static_cast<std::size_t>(map.width) * map.height) {
    throw MapIoError("map has " + std::to_string(map.cells.size()) + " cells for " + std::to_string(map.width) +
                     " x " + std::to_string(map.height));
  }
  if (!(map.resolution > 0.0) || !std::isfinite(map.resolution)) {
    throw MapIoError("map resolution must be positive");
  }
}

// The shortest decimal text that reads back as the same double (0.05, not 0.05000000000000000277).
std::string FormatDouble(double v) {
  for (int precision = 6; precision < 17; ++precision) {
    std::ostringstream out;
    out << std::setprecision(precision) << v;
    if (std::stod(out.str()) == v) return out.str();
  }
  std::ostringstream out;
  out << std::setprecision(17) << v;
  return out.str();
}

}  // namespace

MapMode ParseMapMode(const std::string& text) {
  if (text == "trinary") return MapMode::kTrinary;
  if (text == "scale") return MapMode::kScale;
  if (text == "raw") return MapMode::kRaw;
  throw MapIoError("unknown map mode '" + text + "' (expected trinary, scale or raw)");
}

std::string ToString(MapMode mode) {
  switch (mode) {
    case MapMode::kTrinary:
      return "trinary";
    case MapMode::kScale:
      return "scale";
    case MapMode::kRaw:
      return "raw";
  }
  return "trinary";
}

MapData LoadMap(const std::string& yaml_path, MapMetadata* metadata) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(yaml_path);
  } catch (const YAML::BadFile&) {
    throw MapIoError(yaml_path + ": cannot open the map yaml");
  } catch (const YAML::Exception& e) {
    throw MapIoError(yaml_path + ": not valid yaml (" + e.what() + ")");
  }
  if (!root.IsMap()) throw MapIoError(yaml_path + ": expected a yaml map of map_server fields");

  MapMetadata meta;
  meta.image = Required<std::string>(root, "image", yaml_path);
  meta.resolution = Required<double>(root, "resolution", yaml_path);
  const auto origin = Required<std::vector<double>>(root, "origin", yaml_path);
  if (origin.size() != 3) throw MapIoError(yaml_path + ": field 'origin' must be [x, y, yaw]");
  meta.origin = Eigen::Vector3d(origin[0], origin[1], origin[2]);
  meta.negate = Required<int>(root, "negate", yaml_path) != 0;
  meta.occupied_thresh = Required<double>(root, "occupied_thresh", yaml_path);
  meta.free_thresh = Required<double>(root, "free_thresh", yaml_path);
  if (root["mode"]) meta.mode = ParseMapMode(Required<std::string>(root, "mode", yaml_path));
  if (!(meta.resolution > 0.0) || !std::isfinite(meta.resolution)) {
    throw MapIoError(yaml_path + ": field 'resolution' must be positive");
  }
  if (!(meta.free_thresh >= 0.0 && meta.occupied_thresh <= 1.0 && meta.free_thresh < meta.occupied_thresh)) {
    throw MapIoError(yaml_path + ": fields 'free_thresh' and 'occupied_thresh' must satisfy 0 <= free < occupied <= 1");
  }

  const std::string image_path = meta.image.front() == '/' ? meta.image : Folder(yaml_path) + "/" + meta.image;
  const cv::Mat image = cv::imread(image_path, cv::IMREAD_UNCHANGED);
  if (image.empty()) throw MapIoError(yaml_path + ": cannot read the image '" + image_path + "'");
  if (image.depth() != CV_8U) throw MapIoError(image_path + ": expected an 8-bit image");

  MapData map;
  map.resolution = meta.resolution;
  map.origin = meta.origin;
  map.width = image.cols;
  map.height = image.rows;
  map.cells.assign(static_cast<std::size_t>(map.width) * map.height, kMapUnknown);
  const int channels = image.channels();
  const bool has_alpha = channels == 2 || channels == 4;
  const int colour_channels = has_alpha ? channels - 1 : channels;
  for (int img_row = 0; img_row < image.rows; ++img_row) {
    const unsigned char* pixel = image.ptr<unsigned char>(img_row);
    // Image row 0 is the top of the map; map row 0 is at the origin (bottom).
    const int row = map.height - 1 - img_row;
    for (int col = 0; col < image.cols; ++col, pixel += channels) {
      int sum = 0;
      for (int c = 0; c < colour_channels; ++c) sum += pixel[c];
      const double value = static_cast<double>(sum) / colour_channels;
      std::int8_t& cell = map.at(col, row);
      if (meta.mode == MapMode::kRaw) {
        cell = static_cast<std::int8_t>(static_cast<int>(value));
        continue;
      }
      const double occupancy = meta.negate ? value / 255.0 : (255.0 - value) / 255.0;
      if (meta.mode == MapMode::kScale && has_alpha && pixel[channels - 1] < 255) {
        cell = kMapUnknown;
      } else if (occupancy > meta.occupied_thresh) {
        cell = kMapOccupied;
      } else if (occupancy < meta.free_thresh) {
        cell = kMapFree;
      } else if (meta.mode == MapMode::kTrinary) {
        cell = kMapUnknown;
      } else {
        const double ratio = (occupancy - meta.free_thresh) / (meta.occupied_thresh - meta.free_thresh);
        cell = static_cast<std::int8_t>(1 + static_cast<int>(98.0 * ratio));
      }
    }
  }
  if (metadata != nullptr) *metadata = meta;
  return map;
}

void SaveMap(const MapData& map, const std::string& base_path, const MapSaveOptions& options) {
  ValidateMap(map);
  const std::string pgm_path = base_path + ".pgm";
  const std::string yaml_path = base_path + ".yaml";

  std::ofstream pgm(pgm_path, std::ios::binary);
  if (!pgm) throw MapIoError(pgm_path + ": cannot open for writing");
  pgm << "P5\n# CREATOR: sar_slam " << std::fixed << std::setprecision(3) << map.resolution << " m/pix\n"
      << map.width << " " << map.height << "\n255\n";
  std::vector<unsigned char> row_pixels(static_cast<std::size_t>(map.width));
  for (int row = map.height - 1; row >= 0; --row) {
    for (int col = 0; col < map.width; ++col) {
      const int v = map.at(col, row);
      unsigned char& px = row_pixels[static_cast<std::size_t>(col)];
      switch (options.mode) {
        case MapMode::kTrinary:
          px = v < 0 ? kPixelUnknown
                     : (v >= options.occupied_value ? kPixelOccupied : (v <= options.free_value ? kPixelFree : kPixelUnknown));
          break;
        case MapMode::kScale:
          px = v < 0 ? kPixelUnknown : static_cast<unsigned char>(std::lround(255.0 - 255.0 * v / 100.0));
          break;
        case MapMode::kRaw:
          px = v < 0 ? kPixelRawUnknown : static_cast<unsigned char>(v);
          break;
      }
    }
    pgm.write(reinterpret_cast<const char*>(row_pixels.data()), static_cast<std::streamsize>(row_pixels.size()));
  }
  pgm.close();  // what is still buffered fails here on a full disk, not in the destructor unseen
  if (!pgm) throw MapIoError(pgm_path + ": write failed");

  std::ofstream yaml(yaml_path);
  if (!yaml) throw MapIoError(yaml_path + ": cannot open for writing");
  yaml << "image: " << FileName(pgm_path) << "\n"
       << "mode: " << ToString(options.mode) << "\n"
       << "resolution: " << FormatDouble(map.resolution) << "\n"
       << "origin: [" << FormatDouble(map.origin.x()) << ", " << FormatDouble(map.origin.y()) << ", "
       << FormatDouble(map.origin.z()) << "]\n"
       << "negate: 0\n"
       << "occupied_thresh: " << FormatDouble(options.occupied_thresh) << "\n"
       << "free_thresh: " << FormatDouble(options.free_thresh) << "\n";
  yaml.close();
  if (!yaml) throw MapIoError(yaml_path + ": write failed");
}

}  // namespace sar_slam::core
