#include "sar_slam/ros/scenario_recorder.h"

#include "sar_slam/ros/bag_writer.h"
#include "sar_slam/ros/sim_messages.h"

#include <stdexcept>

namespace sar_slam::ros_bridge {

ScenarioSummary RecordScenario(const core::SceneSpec& scene, const ScenarioOptions& options,
                               const std::string& bag_path) {
  if (options.image_format != "png" && options.image_format != "jpeg") {
    throw std::invalid_argument("image format must be png or jpeg, not '" + options.image_format + "'");
  }
  if (!(options.duration >= 0.0)) throw std::invalid_argument("duration must be >= 0 s");
  core::Simulator sim(scene, options.sim);
  const core::RobotProfile& robot = sim.robot().profile();
  core::WaypointFollower follower(options.route, robot.max_speed, robot.max_turn_rate);
  double route_length = 0.0;
  Eigen::Vector2d previous = scene.start.translation();
  for (const Eigen::Vector2d& w : options.route) {
    route_length += (w - previous).norm();
    previous = w;
  }
  const double limit = options.duration > 0.0 ? options.duration : 3.0 * route_length / robot.max_speed + 60.0;

  BagWriter writer(bag_path);
  Eigen::Isometry3d laser = core::ToIsometry3d(robot.laser_mount);
  laser.translation().z() = robot.laser_height - robot.base_height;
  writer.AddStaticTransform(kBaseFrame, kLaserFrame, laser);
  const bool stereo = options.sim.stereo_rate > 0.0;
  const core::StereoCameraOptions& camera = sim.options().camera;
  if (stereo) {
    Eigen::Isometry3d mount = core::ToIsometry3d(robot.stereo_mount);
    mount.translation().z() = robot.stereo_height - robot.base_height;
    writer.AddStaticTransform(kBaseFrame, kStereoFrame, mount);
    writer.AddStaticTransform(kStereoFrame, kStereoLeftOpticalFrame, OpticalFrame({0.0, camera.baseline / 2.0, 0.0}));
    writer.AddStaticTransform(kStereoFrame, kStereoRightOpticalFrame, OpticalFrame({0.0, -camera.baseline / 2.0, 0.0}));
  }
  ScenarioSummary summary;
  const double t0 = sim.stamp();
  writer.WriteMessage(kGroundTruthObjectsTopic, t0, ObjectMarkers(scene, t0, writer.options().ground_truth_frame));
  double done_at = -1.0;
  while (sim.stamp() - t0 < limit) {
    const auto [v, w] = follower.Command(sim.robot().truth());
    sim.SetCommand(v, w);
    const core::SimTick tick = sim.Step();
    summary.collisions += tick.collided;
    if (tick.odom_due) {
      writer.WriteOdometry(tick.stamp, sim.robot().odom());
      writer.WriteGroundTruth(tick.stamp, sim.robot().truth());
      ++summary.odometry;
    }
    if (tick.laser_due) {
      core::LaserScan scan = sim.Scan();
      scan.frame_id = kLaserFrame;
      writer.WriteScan(scan);
      ++summary.scans;
    }
    if (stereo && tick.stereo_due) {
      const core::StereoPair pair = sim.Stereo();
      writer.WriteMessage(kStereoLeftCompressedTopic, tick.stamp,
                          ToCompressedImage(pair.left, options.image_format, tick.stamp, kStereoLeftOpticalFrame));
      writer.WriteMessage(kStereoRightCompressedTopic, tick.stamp,
                          ToCompressedImage(pair.right, options.image_format, tick.stamp, kStereoRightOpticalFrame));
      writer.WriteMessage(kStereoLeftCameraInfoTopic, tick.stamp,
                          ToCameraInfo(camera, false, tick.stamp, kStereoLeftOpticalFrame));
      writer.WriteMessage(kStereoRightCameraInfoTopic, tick.stamp,
                          ToCameraInfo(camera, true, tick.stamp, kStereoRightOpticalFrame));
      ++summary.stereo_pairs;
    }
    if (options.duration <= 0.0 && follower.done()) {
      if (done_at < 0.0) done_at = sim.stamp();
      if (sim.stamp() - done_at >= 1.0) break;
    }
  }
  writer.Close();
  summary.route_completed = follower.done();
  summary.seconds = sim.stamp() - t0;
  return summary;
}

}  // namespace sar_slam::ros_bridge
