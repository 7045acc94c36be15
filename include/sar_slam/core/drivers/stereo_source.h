// Where the stereo driver's image pairs come from: two cameras (V4L2 devices through
// cv::VideoCapture), one side-by-side camera split in half, or two folders of images played back
// (file-source mode, for replay and tests). ROS-free; ros/stereo_driver.h publishes the pairs.
#pragma once

#include "sar_slam/core/common/params.h"
#include "sar_slam/core/common/status.h"

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace sar_slam::core::drivers {

struct StereoDriverOptions {
  std::string source = "folders";   ///< folders | devices | side_by_side
  std::string left = "";            ///< folder, device (/dev/video0), or video file
  std::string right = "";           ///< folder or device; unused for side_by_side
  double rate = 10.0;               ///< Hz: playback rate of folders, requested fps of devices
  int width = 0;                    ///< requested frame size of devices (0: the device's own)
  int height = 0;
  double exposure = -1.0;           ///< device exposure (CAP_PROP_EXPOSURE units); -1: automatic
  bool loop = true;                 ///< folders: start over after the last pair
  std::string left_camera_info_url = "";   ///< camera_info_manager URL (file:///...yaml)
  std::string right_camera_info_url = "";
  std::string left_frame_id = "stereo_left_optical_frame";
  std::string right_frame_id = "stereo_right_optical_frame";
  double reconnect_max = 2.0;       ///< s, longest wait between reopening attempts of devices

  static const OptionSchema<StereoDriverOptions>& Schema();
  Status Validate() const { return Schema().Validate(*this); }
};

/// One pair. `skew` is the time between taking the left and the right frame (0 for folders).
struct StereoFrame {
  cv::Mat left;
  cv::Mat right;
  std::string name;      ///< file name of a folder pair, "" for devices
  double skew = 0.0;     ///< s
};

class StereoSource {
 public:
  virtual ~StereoSource() = default;
  /// @return ok, or what is wrong (missing folder, unmatched files, a device that does not open).
  virtual Status Open() = 0;
  /// The next pair, or why there is none (end of a non-looping folder, a failed grab).
  virtual Result<StereoFrame> Grab() = 0;
  /// "folders LEFT | RIGHT", "devices /dev/video0 | /dev/video1", ...
  virtual std::string Describe() const = 0;
};

/// Pairs of images with the same file name in two folders, in name order (50.jpg, 60.jpg ...).
class FolderStereoSource : public StereoSource {
 public:
  FolderStereoSource(std::string left, std::string right, bool loop)
      : left_(std::move(left)), right_(std::move(right)), loop_(loop) {}
  /// Lists the folders: an image without its partner, or no pair at all, is an error naming them.
  Status Open() override;
  Result<StereoFrame> Grab() override;
  std::string Describe() const override { return "folders " + left_ + " | " + right_; }
  std::size_t pairs() const { return names_.size(); }

 private:
  std::string left_, right_;
  bool loop_;
  std::vector<std::string> names_;
  std::size_t next_ = 0;
};

/// Two cameras, or one side-by-side camera (right empty) whose frame is split into halves.
class CaptureStereoSource : public StereoSource {
 public:
  CaptureStereoSource(const StereoDriverOptions& options, bool side_by_side)
      : options_(options), side_by_side_(side_by_side) {}
  Status Open() override;
  Result<StereoFrame> Grab() override;
  std::string Describe() const override;

 private:
  Status OpenOne(const std::string& device, cv::VideoCapture* capture);

  StereoDriverOptions options_;
  bool side_by_side_;
  cv::VideoCapture left_, right_;
};

/// The source the options describe (not opened).
std::unique_ptr<StereoSource> MakeStereoSource(const StereoDriverOptions& options);

}  // namespace sar_slam::core::drivers
