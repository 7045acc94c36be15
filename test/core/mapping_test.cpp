#include "sar_slam/core/eval/map_agreement.h"
#include "sar_slam/core/mapping/odometry_pipeline.h"
#include "sar_slam/core/mapping/pipeline_factory.h"
#include "sar_slam/core/sim/segment_world.h"
#include "sar_slam/core/viz/map_render.h"

#include <gtest/gtest.h>

namespace sar_slam::core {
namespace {

TEST(MapAgreement, CountsEndpointsWithinOneCellOfAnOccupiedCell) {
  MapData map;
  map.resolution = 1.0;
  map.width = 5;
  map.height = 5;
  map.cells.assign(25, kMapFree);
  map.at(2, 2) = kMapOccupied;
  map.at(4, 4) = 64;  // below the occupied value 65: does not count
  const std::vector<Eigen::Vector2d> endpoints = {
      {2.5, 2.5},    // on it
      {1.01, 1.01},  // diagonal neighbour cell (1, 1)
      {3.99, 3.99},  // cell (3, 3): diagonal neighbour
      {0.99, 2.5},   // cell (0, 2): two cells away
      {4.5, 4.5},    // next to the 64 cell only
      {-0.5, 2.5},   // outside the map
  };
  const MapAgreement score = ScoreMapAgreement(map, endpoints);
  EXPECT_EQ(score.endpoints, 6u);
  EXPECT_EQ(score.agreeing, 3u);
  EXPECT_DOUBLE_EQ(score.fraction(), 0.5);
  EXPECT_DOUBLE_EQ(ScoreMapAgreement(map, {}).fraction(), 0.0);
}

TEST(OdometryPipeline, ExactPosesGiveWallsWhereTheyAre) {
  SegmentWorld world;
  world.AddBox({-3.0, -2.0}, {3.0, 2.0});
  Result<std::shared_ptr<MappingPipeline>> created = CreatePipeline("odometry", ParamMap{}, 0);
  ASSERT_TRUE(created.ok()) << created.error();
  MappingPipeline& pipeline = *created.value();
  const LaserProfile urg = LaserProfile::HokuyoUrg04lx();
  std::vector<Eigen::Vector2d> endpoints;
  for (int i = 0; i < 20; ++i) {
    ScanInput input;
    input.odom_pose = Pose2D(-1.0 + 0.1 * i, 0.0, 0.05 * i);
    input.laser_mount = Pose2D(0.1, 0.0, 0.0);
    input.scan = SimulateScan(world, input.odom_pose * input.laser_mount, urg, i * 0.1, nullptr);
    ASSERT_TRUE(pipeline.AddScan(input));
    const auto points = ScanToPoints(input.scan, input.odom_pose * input.laser_mount);
    endpoints.insert(endpoints.end(), points.begin(), points.end());
  }
  ASSERT_EQ(pipeline.trajectory().size(), 20u);
  EXPECT_DOUBLE_EQ(pipeline.trajectory()[3].stamp, 0.30000000000000004);
  const MapData map = pipeline.Map();
  // Exact poses: every endpoint lies on the wall the map drew.
  EXPECT_GT(ScoreMapAgreement(map, endpoints).fraction(), 0.99);
  // A point in the middle of the room is free, the wall at x = 3 is occupied.
  auto value_at = [&](double x, double y) {
    return map.at(static_cast<int>(std::floor((x - map.origin.x()) / map.resolution)),
                  static_cast<int>(std::floor((y - map.origin.y()) / map.resolution)));
  };
  EXPECT_EQ(value_at(0.0, 0.5), kMapFree);
  EXPECT_EQ(value_at(3.0, 0.3), kMapOccupied);
}

TEST(PipelineFactory, UnknownNamesAndKeysAreErrors) {
  const auto unknown = CreatePipeline("gmapping", ParamMap{}, 0);
  ASSERT_FALSE(unknown.ok());
  EXPECT_EQ(unknown.error(), "unknown pipeline 'gmapping' (known: odometry, dpslam)");
  ParamMap params;
  params.Set("grid/resolutoin", 0.1);
  const auto misspelt = CreatePipeline("odometry", params, 0);
  ASSERT_FALSE(misspelt.ok());
  EXPECT_NE(misspelt.error().find("grid/resolutoin"), std::string::npos) << misspelt.error();
  EXPECT_NE(DescribePipelineOptions("odometry").find("grid/resolution"), std::string::npos);
}

TEST(MapRender, ScalesSmallMapsAndDrawsNorthUp) {
  MapData map;
  map.resolution = 0.5;
  map.width = 4;
  map.height = 2;
  map.cells = {kMapOccupied, kMapFree, kMapFree, kMapFree,   // row 0 (south)
               kMapUnknown, kMapFree, kMapFree, kMapFree};  // row 1 (north)
  const cv::Mat image = RenderMap(map, {});
  ASSERT_EQ(image.cols, 800);
  ASSERT_EQ(image.rows, 400);
  // The occupied cell (0, 0) is the bottom-left of the picture; the unknown cell (0, 1) the top-left.
  EXPECT_EQ(image.at<cv::Vec3b>(399, 0), cv::Vec3b(0, 0, 0));
  EXPECT_EQ(image.at<cv::Vec3b>(0, 0), cv::Vec3b(160, 160, 160));
  EXPECT_EQ(image.at<cv::Vec3b>(0, 799), cv::Vec3b(255, 255, 255));
}

}  // namespace
}  // namespace sar_slam::core
