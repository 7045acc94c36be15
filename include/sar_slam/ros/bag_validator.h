// Checks that a bag is a usable mapping input, in the spirit of cartographer_rosbag_validate: it
// reads every message once and reports, per topic and for the tf tree, what would make a SLAM
// node misbehave. Errors are what breaks a replay or a mapper; warnings are worth a look.
//
// Errors
//   - a header stamp that repeats or goes backwards on a topic (per parent/child pair on /tf);
//   - a LaserScan topic whose beam count, angle_min or angle_increment changes, or whose scans have
//     a non-positive increment, range_min >= range_max, or intensities of another length;
//   - a frame with two parents in tf, a cycle in tf, a `map` frame in tf (a mapping input must not
//     carry the map -> odom correction it is meant to produce; --allow-map-frame lifts this);
//   - a scan frame with no tf path to the odometry frame while the bag has tf;
//   - no LaserScan topic at all.
// Warnings
//   - a gap between consecutive messages longer than gap_factor x the topic's median period;
//   - frame ids that are empty or start with '/' (tf2 refuses them), that change within a topic;
//   - angle_max that disagrees with angle_min + (n - 1) angle_increment;
//   - no odometry topic, no tf at all.
#pragma once

#include <cstddef>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace sar_slam::ros_bridge {

class BagValidateError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct BagValidateOptions {
  bool allow_map_frame = false;  ///< a localization input may carry map -> odom
  double gap_factor = 5.0;       ///< gaps longer than this many median periods are reported
  std::string map_frame = "map";
};

enum class Severity { kError, kWarning };

struct Finding {
  Severity severity = Severity::kError;
  std::string topic;  ///< "" for bag-wide findings (tf tree)
  std::string message;
};

/// What one topic holds.
struct TopicSummary {
  std::string topic;
  std::string type;
  std::size_t messages = 0;
  double first_stamp = 0.0;  ///< header stamps (bag time for messages without a header)
  double last_stamp = 0.0;
  double median_period = 0.0;  ///< s; 0 with fewer than two messages
  double max_gap = 0.0;        ///< s, the longest step between consecutive messages
  double max_gap_at = 0.0;     ///< stamp of the message that ends the longest gap
  std::size_t backwards = 0;   ///< stamps earlier than the previous message's
  std::size_t duplicates = 0;  ///< stamps equal to the previous message's
  std::optional<std::size_t> beams;  ///< LaserScan: the beam count of the first scan
  std::string frame_id;              ///< the first message's frame
};

struct BagReport {
  std::string path;
  std::vector<TopicSummary> topics;           ///< sorted by topic name
  std::map<std::string, std::string> parent;  ///< tf: child frame -> parent frame
  std::vector<Finding> findings;

  std::size_t errors() const;
  std::size_t warnings() const;
};

/// Reads and checks the whole bag. @throws BagValidateError if it cannot be opened or read.
BagReport ValidateBag(const std::string& path, const BagValidateOptions& options = {});

/// A readable report: one line per topic (type, count, span, rate, largest gap), the tf tree,
/// then every finding, and a last line "N errors, M warnings".
std::string FormatBagReport(const BagReport& report);

}  // namespace sar_slam::ros_bridge
