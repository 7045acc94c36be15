// A planar pose at a time: the element of a trajectory (TUM files, nav_msgs/Path, offline output).
#pragma once

#include "sar_slam/core/geometry/pose2d.h"

#include <vector>

namespace sar_slam::core {

struct StampedPose2D {
  double stamp = 0.0;  ///< seconds (the clock of the data: sensor or simulation time)
  Pose2D pose;

  StampedPose2D() = default;
  StampedPose2D(double stamp_in, const Pose2D& pose_in) : stamp(stamp_in), pose(pose_in) {}
};

/// Poses in the order they were estimated (stamps are not required to increase).
using Trajectory2D = std::vector<StampedPose2D>;

}  // namespace sar_slam::core
