// map_server's map format (a yaml file plus a pgm/png image) in both directions, without ROS.
// Reading follows map_server's rules (trinary, scale and raw modes, negate, thresholds); writing
// follows map_saver's (occupied 0, free 254, unknown 205 in trinary mode).
#pragma once

#include "sar_slam/core/grid/map_data.h"

#include <stdexcept>
#include <string>

namespace sar_slam::core {

/// Any failure to read or write a map file; the message names the file and, for a bad field, the field.
class MapIoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class MapMode {
  kTrinary,  ///< occupied / free / unknown only
  kScale,    ///< probabilities between the thresholds kept as 1..99
  kRaw,      ///< pixel value is the cell value (0..100, 255 = unknown)
};

/// Parses "trinary", "scale" or "raw". @throws MapIoError for anything else.
MapMode ParseMapMode(const std::string& text);
std::string ToString(MapMode mode);

/// The fields of a map_server yaml file.
struct MapMetadata {
  std::string image;             ///< image path as written in the yaml (relative to the yaml's folder)
  double resolution = 0.05;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  bool negate = false;
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
  MapMode mode = MapMode::kTrinary;
};

/// Reads a map_server yaml and the image it names.
/// @param yaml_path  the yaml file; a relative `image:` is taken relative to its folder.
/// @param metadata   if not null, receives the yaml's fields.
/// @throws MapIoError when a file is missing or unreadable, a required field (image, resolution,
///         origin, negate, occupied_thresh, free_thresh) is missing or has the wrong type, or a value
///         is out of range (resolution <= 0, thresholds outside [0, 1] or free >= occupied).
MapData LoadMap(const std::string& yaml_path, MapMetadata* metadata = nullptr);

/// What SaveMap writes.
struct MapSaveOptions {
  MapMode mode = MapMode::kTrinary;
  /// Thresholds on the cell values 0..100 (trinary mode): value >= occupied_value is written occupied,
  /// value <= free_value free, anything else unknown. free_value 19 (not map_saver's 25) agrees with
  /// free_thresh 0.196, so a cell written free is read back free and nothing else is.
  int occupied_value = 65;
  int free_value = 19;
  /// Written into the yaml for map_server to read back.
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
};

/// Writes `base_path`.pgm and `base_path`.yaml (image named by its file name, so the pair can be
/// moved together). In trinary and raw mode, loading the files gives back the saved cells exactly
/// (trinary: after thresholding) and saving those again gives byte-identical files. Scale mode keeps
/// occupancy to about 1 % (a pgm has no alpha channel, so unknown is written 205, which reads back as
/// barely above free_thresh).
/// @throws MapIoError when a file cannot be written or the map is empty or inconsistent.
void SaveMap(const MapData& map, const std::string& base_path, const MapSaveOptions& options = {});

}  // namespace sar_slam::core
