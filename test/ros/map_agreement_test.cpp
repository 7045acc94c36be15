// Map agreement as the end-to-end oracle of the odometry pipeline: the Intel log mapped with its
// corrected poses must explain its own scans clearly better than the same scans mapped with the
// drifting odometry. Runs the real chain: CARMEN reader -> bag writer -> offline_mapper.
#include "sar_slam/core/eval/trajectory_error.h"
#include "sar_slam/core/grid/map_io.h"
#include "sar_slam/core/io/carmen_log.h"
#include "sar_slam/core/io/tum.h"
#include "sar_slam/ros/dataset_conversion.h"
#include "sar_slam/ros/offline_mapper.h"

#include "../support/datasets.h"

#include <gtest/gtest.h>
#include <ros/time.h>

#include <filesystem>
#include <fstream>

namespace sar_slam::ros_bridge {
namespace {

namespace fs = std::filesystem;

struct Mapped {
  OfflineMapperReport report;
  std::size_t poses = 0;
};

Mapped ConvertAndMap(const std::string& log_path, const fs::path& dir) {
  ros::Time::init();
  fs::create_directories(dir);
  const std::string bag = (dir / "log.bag").string();
  {
    BagWriter writer(bag);
    ConvertCarmenLog(core::ReadCarmenLogFile(log_path), writer);
    writer.Close();
  }
  OfflineMapperOptions options;
  options.bag = bag;
  options.pipeline = "odometry";
  options.out_dir = (dir / "out").string();
  const core::Result<OfflineMapperReport> result = RunOfflineMapper(options);
  if (!result.ok()) ADD_FAILURE() << result.error();
  Mapped mapped;
  if (result.ok()) mapped.report = result.value();
  mapped.poses = core::ReadTumFile(options.out_dir + "/trajectory.tum").poses.size();
  return mapped;
}

TEST(MapAgreement, CorrectedIntelPosesScoreClearlyHigherThanOdometry) {
  SAR_SLAM_REQUIRE_DATASET(corrected, "laser2d/radish/intel-corrected.log");
  SAR_SLAM_REQUIRE_DATASET(noisy, "laser2d/radish/intel-noisy-odom.log");
  const fs::path dir = fs::temp_directory_path() / ("sar_slam_map_agreement_" + std::to_string(::getpid()));
  const Mapped good = ConvertAndMap(corrected, dir / "corrected");
  const Mapped bad = ConvertAndMap(noisy, dir / "noisy");
  // Every scan the converter wrote is used (the 4 backwards-stamped intel scans never reach the bag).
  EXPECT_EQ(good.report.scans_used, good.report.scans_read);
  EXPECT_EQ(bad.report.scans_used, bad.report.scans_read);
  EXPECT_GE(good.report.scans_used, 900u);
  EXPECT_EQ(good.poses, good.report.scans_used);
  // Figures measured when the test was written: corrected 0.962, odometry 0.585.
  EXPECT_GT(good.report.map_agreement, 0.90);
  EXPECT_LT(bad.report.map_agreement, good.report.map_agreement - 0.25)
      << "corrected " << good.report.map_agreement << ", odometry " << bad.report.map_agreement;
  std::cout << "map agreement: corrected " << good.report.map_agreement << ", odometry "
            << bad.report.map_agreement << " (outputs in " << dir << ")\n";
}

// The odometry pipeline's trajectory is the log's odometry, so its error against the reference is
// the figure the dataset publishes for odometry alone (README: intel ATE 13.3 m, aces 17.9 m). This
// pins the whole chain: reader, converter, bag, tf interpolation, TUM output and the evaluation.
TEST(OdometryPipeline, ReproducesThePublishedOdometryError) {
  const struct {
    const char* log;
    const char* reference;
    double ate;
  } cases[] = {{"laser2d/radish/intel-noisy-odom.log", "laser2d/radish/intel-reference.tum", 13.3},
               {"laser2d/radish/aces-noisy-odom.log", "laser2d/radish/aces-reference.tum", 17.9}};
  const fs::path dir = fs::temp_directory_path() / ("sar_slam_odometry_error_" + std::to_string(::getpid()));
  for (const auto& c : cases) {
    SAR_SLAM_REQUIRE_DATASET(log, c.log);
    SAR_SLAM_REQUIRE_DATASET(reference, c.reference);
    const fs::path out = dir / fs::path(c.log).stem();
    ConvertAndMap(log, out);
    const core::TrajectoryError e = core::EvaluateTrajectory(core::ReadTumFile(reference).poses,
                                                             core::ReadTumFile((out / "out/trajectory.tum").string()).poses);
    EXPECT_NEAR(e.ate_rmse, c.ate, 0.05) << c.log;
    EXPECT_GE(e.matched, e.reference_poses * 99 / 100) << c.log;
    std::cout << c.log << ": " << core::FormatTrajectoryError(e);
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace sar_slam::ros_bridge
