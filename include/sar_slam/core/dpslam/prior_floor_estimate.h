// The motion prior's floor (ScanMatcherOptions::prior_floor_*) estimated from the data: the local
// scan matcher's corrections of the odometry, step by step. Each accepted local match moves the
// step's odometry increment by a small correction (x and y in the robot frame, and heading); the
// spread of the recent corrections says how much the odometry errs per step beyond what grows with
// the distance. Clean simulated odometry gets corrections of a millimetre or less, real wheels
// centimetres: one fixed floor cannot suit both (BENCHMARKS.md, "the motion prior's floor").
//
// The spread is robust (1.4826 times the median absolute correction, the standard deviation of a
// Gaussian without its outliers: a failed match or a wheel slip moves it little) and taken over a
// window of the last corrections, so it follows a robot that drives from a floor onto rubble. Only
// steps in which the odometry moved count: a robot standing still (at a victim, waiting for the
// operator) gets corrections of nothing, and a long stop would otherwise fill the window with
// zeros and tighten the prior for the drive after it.
#pragma once

#include "sar_slam/core/common/binary_io.h"
#include "sar_slam/core/common/status.h"
#include "sar_slam/core/geometry/pose2d.h"

#include <Eigen/Core>

#include <cstddef>
#include <deque>

namespace sar_slam::core {

/// Standard deviations added to a step's motion prior: in x and y (m), and in heading (rad).
struct PriorFloor {
  double linear = 0.0;
  double angular = 0.0;
};

class PriorFloorEstimate {
 public:
  /// Corrections before which Floor() gives its ceiling: fewer say too little about the spread.
  static constexpr std::size_t kMinCorrections = 20;

  /// Keeps the last `window` corrections (at least 1).
  explicit PriorFloorEstimate(std::size_t window);

  /// A step moved when its odometry increment is at least this long or turns at least this much.
  static constexpr double kMovedLinear = 0.001;   ///< m
  static constexpr double kMovedAngular = 0.001;  ///< rad

  /// One step's correction: the local matcher's pose of the scan seen from the odometry's
  /// prediction of it (Between(predicted, matched)), kept when `odometry_step` (the odometry's
  /// increment over the step) moved. @return whether it was kept.
  bool Add(const Pose2D& correction, const Pose2D& odometry_step);
  std::size_t size() const { return corrections_.size(); }

  /// 1.4826 times the median absolute correction in x, in y and in heading (zero when empty).
  Eigen::Vector3d Spread() const;
  /// The floor the spread gives: the larger of the x and y spreads, and the heading's, each held
  /// within [lowest, highest]; `highest` until kMinCorrections corrections are in.
  PriorFloor Floor(const PriorFloor& lowest, const PriorFloor& highest) const;

  /// The window, for the filter's state files.
  void Save(BinaryWriter& out) const;
  /// Reads what Save wrote; on an error leaves this estimate unchanged.
  Status Load(BinaryReader& in);

 private:
  std::size_t window_;
  std::deque<Eigen::Vector3d> corrections_;
};

}  // namespace sar_slam::core
