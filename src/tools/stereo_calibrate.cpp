// stereo_calibrate --left 'GLOB' --right 'GLOB' --board WxH --square METRES --out DIR
// Calibrates a stereo rig from chessboard pairs (sar_slam/core/calib/stereo_calibration.h) and
// writes DIR/left.yaml and DIR/right.yaml (ROS camera_info, for stereo_driver's
// *_camera_info_url). Last line: RESULT rms=<px> baseline=<m> pairs=<used>/<given>.
#include "sar_slam/core/calib/stereo_calibration.h"
#include "sar_slam/core/io/text_fields.h"

#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

namespace {

constexpr char kUsage[] =
    "usage: stereo_calibrate --left 'GLOB' --right 'GLOB' --board WxH --square METRES --out DIR\n"
    "  --left, --right  shell patterns of the left and right images (quoted); sorted names pair up\n"
    "  --board WxH      inner corners per row x per column (default 9x6)\n"
    "  --square M       side of one square in metres (required)\n"
    "  --out DIR        where left.yaml and right.yaml are written\n";

int UsageError(const std::string& message) {
  std::cerr << "stereo_calibrate: " << message << "\n" << kUsage;
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  namespace calib = sar_slam::core::calib;
  std::string left, right, out;
  calib::StereoCalibrationInput input;
  input.square = 0.0;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-h" || arg == "--help") {
      std::cout << kUsage;
      return 0;
    }
    if (i + 1 >= argc) return UsageError(arg + " needs a value (or is unknown)");
    const std::string value = argv[++i];
    if (arg == "--left") {
      left = value;
    } else if (arg == "--right") {
      right = value;
    } else if (arg == "--out") {
      out = value;
    } else if (arg == "--board") {
      int w = 0, h = 0;
      char x = 0;
      std::istringstream in(value);
      if (!(in >> w >> x >> h) || x != 'x' || w < 2 || h < 2 || !in.eof()) {
        return UsageError("--board must be WxH, like 9x6");
      }
      input.board = cv::Size(w, h);
    } else if (arg == "--square") {
      if (!sar_slam::core::ParsePositiveArgument(value, &input.square)) {
        return UsageError("--square must be a positive length in metres");
      }
    } else {
      return UsageError("unknown option '" + arg + "'");
    }
  }
  if (left.empty() || right.empty() || out.empty() || input.square <= 0.0) {
    return UsageError("--left, --right, --square and --out are required");
  }
  input.left = calib::GlobPaths(left);
  input.right = calib::GlobPaths(right);
  if (input.left.empty()) return UsageError("no image matches --left '" + left + "'");
  if (input.right.empty()) return UsageError("no image matches --right '" + right + "'");
  const sar_slam::core::Result<calib::StereoCalibration> result = calib::CalibrateStereo(input);
  if (!result.ok()) {
    std::cerr << "stereo_calibrate: " << result.error() << "\n";
    return 1;
  }
  const calib::StereoCalibration& c = result.value();
  for (const std::string& why : c.skipped) std::cout << "skipped " << why << "\n";
  std::error_code error;
  std::filesystem::create_directories(out, error);
  for (const auto& [name, camera] : {std::pair{"left", &c.left}, std::pair{"right", &c.right}}) {
    const std::string path = out + "/" + name + ".yaml";
    std::ofstream file(path);
    file << calib::CameraInfoYaml(name, c.image_size, *camera);
    if (!file) {
      std::cerr << "stereo_calibrate: cannot write " << path << "\n";
      return 1;
    }
    std::cout << "wrote " << path << "\n";
  }
  std::cout << "RESULT rms=" << c.rms << " baseline=" << c.baseline << " pairs=" << c.pairs_used << "/" << c.pairs_given
            << std::endl;
  return 0;
}
