#include "sar_slam/core/drivers/stereo_source.h"

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <set>

namespace sar_slam::core::drivers {
namespace {

namespace fs = std::filesystem;

bool IsImage(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  static const std::set<std::string> kImages = {".jpg", ".jpeg", ".png", ".pgm", ".ppm", ".bmp", ".tif", ".tiff"};
  return kImages.count(ext) > 0;
}

// Names in "natural" order, so 9.jpg comes before 10.jpg: digits compare as numbers.
bool NaturalLess(const std::string& a, const std::string& b) {
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (std::isdigit(static_cast<unsigned char>(a[i])) && std::isdigit(static_cast<unsigned char>(b[j]))) {
      std::size_t ie = i, je = j;
      while (ie < a.size() && std::isdigit(static_cast<unsigned char>(a[ie]))) ++ie;
      while (je < b.size() && std::isdigit(static_cast<unsigned char>(b[je]))) ++je;
      const std::string na = a.substr(i, ie - i), nb = b.substr(j, je - j);
      const std::string ta = na.substr(std::min(na.find_first_not_of('0'), na.size()));
      const std::string tb = nb.substr(std::min(nb.find_first_not_of('0'), nb.size()));
      if (ta.size() != tb.size()) return ta.size() < tb.size();
      if (ta != tb) return ta < tb;
      i = ie;
      j = je;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i;
      ++j;
    }
  }
  return a.size() - i < b.size() - j;
}

Result<std::set<std::string>> ListImages(const std::string& folder) {
  std::error_code error;
  if (!fs::is_directory(folder, error)) return Status::Error("image folder " + folder + " does not exist: check the left/right parameters");
  std::set<std::string> names;
  for (const fs::directory_entry& entry : fs::directory_iterator(folder, error)) {
    if (entry.is_regular_file() && IsImage(entry.path())) names.insert(entry.path().filename().string());
  }
  return names;
}

}  // namespace

const OptionSchema<StereoDriverOptions>& StereoDriverOptions::Schema() {
  using O = StereoDriverOptions;
  static const OptionSchema<O> schema =
      OptionSchema<O>()
          .String("source", &O::source, {"folders", "devices", "side_by_side"},
                  "folders: play two image folders; devices: two cameras; side_by_side: one camera split in half")
          .String("left", &O::left, {}, "left folder, device (/dev/video0) or video file")
          .String("right", &O::right, {}, "right folder or device (unused for side_by_side)")
          .Double("rate", &O::rate, Range::OpenClosed(0.0, 200.0), "Hz: folder playback rate, device frame rate")
          .Int("width", &O::width, Range::Closed(0, 8192), "device frame width; 0: the device's own")
          .Int("height", &O::height, Range::Closed(0, 8192), "device frame height; 0: the device's own")
          .Double("exposure", &O::exposure, Range::AtLeast(-1.0), "device exposure (OpenCV CAP_PROP_EXPOSURE); -1: automatic")
          .Bool("loop", &O::loop, "folders: start over after the last pair")
          .String("left_camera_info_url", &O::left_camera_info_url, {}, "camera_info_manager URL of the left calibration")
          .String("right_camera_info_url", &O::right_camera_info_url, {}, "camera_info_manager URL of the right calibration")
          .String("left_frame_id", &O::left_frame_id, {}, "optical frame of the left images")
          .String("right_frame_id", &O::right_frame_id, {}, "optical frame of the right images")
          .Double("reconnect_max", &O::reconnect_max, Range::OpenClosed(0.0, 60.0),
                  "s, longest wait between attempts to reopen a camera that failed")
          .Rule("left is given", {"left"}, [](const O& o) { return !o.left.empty(); })
          .Rule("right is given unless source is side_by_side", {"source", "right"},
                [](const O& o) { return o.source == "side_by_side" || !o.right.empty(); });
  return schema;
}

Status FolderStereoSource::Open() {
  const Result<std::set<std::string>> left = ListImages(left_);
  if (!left.ok()) return left.status();
  const Result<std::set<std::string>> right = ListImages(right_);
  if (!right.ok()) return right.status();
  Status status;
  for (const std::string& name : left.value()) {
    if (right.value().count(name) == 0) status.Add("left image " + name + " has no partner in " + right_);
  }
  for (const std::string& name : right.value()) {
    if (left.value().count(name) == 0) status.Add("right image " + name + " has no partner in " + left_);
  }
  if (!status.ok()) return status;
  names_.assign(left.value().begin(), left.value().end());
  std::sort(names_.begin(), names_.end(), NaturalLess);
  if (names_.empty()) return Status::Error("no images in " + left_ + " and " + right_);
  next_ = 0;
  return Status::Ok();
}

Result<StereoFrame> FolderStereoSource::Grab() {
  if (names_.empty()) return Status::Error(Describe() + " is not open");
  if (next_ >= names_.size()) {
    if (!loop_) return Status::Error("end of " + Describe());
    next_ = 0;
  }
  StereoFrame frame;
  frame.name = names_[next_++];
  frame.left = cv::imread(left_ + "/" + frame.name, cv::IMREAD_COLOR);
  frame.right = cv::imread(right_ + "/" + frame.name, cv::IMREAD_COLOR);
  if (frame.left.empty() || frame.right.empty()) return Status::Error("cannot read the pair " + frame.name + " of " + Describe());
  if (frame.left.size() != frame.right.size()) return Status::Error("the pair " + frame.name + " has images of different sizes");
  return frame;
}

std::string CaptureStereoSource::Describe() const {
  return side_by_side_ ? "side-by-side camera " + options_.left : "cameras " + options_.left + " | " + options_.right;
}

Status CaptureStereoSource::OpenOne(const std::string& device, cv::VideoCapture* capture) {
  capture->release();
  // A number names a V4L2 index; anything else is a device path or a video file.
  const bool index = !device.empty() && std::all_of(device.begin(), device.end(), [](unsigned char c) { return std::isdigit(c); });
  const bool opened = index ? capture->open(std::stoi(device), cv::CAP_V4L2) : capture->open(device);
  if (!opened) return Status::Error("cannot open camera " + device + ": check the device parameter (ls /dev/video*)");
  if (options_.width > 0) capture->set(cv::CAP_PROP_FRAME_WIDTH, options_.width * (side_by_side_ ? 2 : 1));
  if (options_.height > 0) capture->set(cv::CAP_PROP_FRAME_HEIGHT, options_.height);
  capture->set(cv::CAP_PROP_FPS, options_.rate);
  if (options_.exposure >= 0.0) capture->set(cv::CAP_PROP_EXPOSURE, options_.exposure);
  return Status::Ok();
}

Status CaptureStereoSource::Open() {
  Status status = OpenOne(options_.left, &left_);
  if (status.ok() && !side_by_side_) status = OpenOne(options_.right, &right_);
  return status;
}

Result<StereoFrame> CaptureStereoSource::Grab() {
  StereoFrame frame;
  if (side_by_side_) {
    cv::Mat both;
    if (!left_.read(both) || both.empty()) return Status::Error("no frame from " + Describe());
    const int half = both.cols / 2;
    frame.left = both(cv::Rect(0, 0, half, both.rows)).clone();
    frame.right = both(cv::Rect(half, 0, half, both.rows)).clone();
    return frame;
  }
  // grab() both first, retrieve() after: the two exposures are as close together as the devices
  // allow, and the time between the two grabs is the pair's skew.
  const bool left_ok = left_.grab();
  const auto t1 = std::chrono::steady_clock::now();
  const bool right_ok = right_.grab();
  const auto t2 = std::chrono::steady_clock::now();
  if (!left_ok || !right_ok || !left_.retrieve(frame.left) || !right_.retrieve(frame.right)) {
    return Status::Error("no frame from " + std::string(!left_ok ? options_.left : options_.right));
  }
  frame.skew = std::chrono::duration<double>(t2 - t1).count();
  return frame;
}

std::unique_ptr<StereoSource> MakeStereoSource(const StereoDriverOptions& options) {
  if (options.source == "folders") return std::make_unique<FolderStereoSource>(options.left, options.right, options.loop);
  return std::make_unique<CaptureStereoSource>(options, options.source == "side_by_side");
}

}  // namespace sar_slam::core::drivers
