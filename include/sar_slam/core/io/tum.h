// TUM trajectory files (Sturm et al., "A Benchmark for the Evaluation of RGB-D SLAM Systems",
// IROS 2012): one pose a line, `stamp x y z qx qy qz qw`, '#' starts a comment line. This is the
// format evo and the TUM scripts score against, and what offline_mapper writes as trajectory.tum.
//
// Planar use: a Pose2D is written with z = 0 and the quaternion of a rotation about z; reading keeps
// x, y and the yaw of the quaternion and drops z, roll and pitch.
//
// Numbers are written as the shortest decimal that reads back to the same double (std::to_chars),
// always in fixed notation, so a write-read round trip is exact for stamps and positions, and a
// microsecond stamp near 1e9 s (2^-23 s resolution there) is written with its six decimals.
#pragma once

#include "sar_slam/core/geometry/stamped_pose2d.h"

#include <cstddef>
#include <iosfwd>
#include <stdexcept>
#include <string>
#include <vector>

namespace sar_slam::core {

/// A file that cannot be opened or written, or a pose that cannot be written (not finite).
class TumIoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One line that was not a pose; `message` names the line and what is wrong with it.
struct TumLineError {
  std::size_t line = 0;  ///< 1-based line number
  std::string message;
};

struct TumReadResult {
  Trajectory2D poses;               ///< the poses of the well-formed lines, in file order
  std::vector<TumLineError> errors; ///< malformed lines, skipped
  std::size_t comment_lines = 0;    ///< lines starting with '#'
  std::size_t blank_lines = 0;
};

/// Largest |‖q‖ − 1| accepted when reading, the tolerance tf2's BufferCore applies to transforms.
/// The quaternion is normalized before its yaw is taken.
constexpr double kTumQuaternionNormTolerance = 1e-2;

/// The line for one pose, without the newline, e.g. "1.5 2 -0.25 0 0 0 0.7071067811865475 0.7071067811865476".
/// Non-finite values are written as "nan"/"inf" (WriteTum refuses them; this function does not check).
std::string FormatTumLine(const StampedPose2D& pose);

/// Writes a header comment ("# stamp x y z qx qy qz qw") and one line a pose.
/// @throws TumIoError naming the pose index when a stamp or pose value is not finite (nothing is
///         written then), or when the stream fails.
void WriteTum(std::ostream& out, const Trajectory2D& poses);

/// WriteTum into a new file at `path` (replaced if it exists).
/// @throws TumIoError when the file cannot be created or written, or as WriteTum.
void WriteTumFile(const std::string& path, const Trajectory2D& poses);

/// Reads every line: blank lines and '#' comments are counted; a line must hold exactly eight
/// finite numbers with a quaternion of unit norm (within kTumQuaternionNormTolerance), otherwise it
/// is reported in `errors` with its line number and skipped. Never throws on content.
TumReadResult ReadTum(std::istream& in);

/// ReadTum on the file at `path`. @throws TumIoError when the file cannot be opened.
TumReadResult ReadTumFile(const std::string& path);

}  // namespace sar_slam::core
