// Test node of param_loader.test: reads its private namespace from the parameter server.
#include "sar_slam/core/common/params.h"
#include "sar_slam/core/grid/grid_options.h"
#include "sar_slam/ros/param_loader.h"

#include "../support/datasets.h"

#include <gtest/gtest.h>
#include <ros/ros.h>

#include <string>

namespace sar_slam::ros_bridge {
namespace {

// The entries of `params` under `prefix`, with the prefix removed from their keys.
core::ParamMap Section(const core::ParamMap& params, const std::string& prefix) {
  core::ParamMap section;
  for (const std::string& key : params.KeysUnder(prefix)) section.Set(key.substr(prefix.size() + 1), *params.Find(key));
  return section;
}

void ExpectSameTree(const core::ParamMap& actual, const core::ParamMap& expected) {
  EXPECT_EQ(actual.KeysUnder(""), expected.KeysUnder(""));
  for (const auto& [key, value] : expected.values()) {
    const core::ParamValue* got = actual.Find(key);
    ASSERT_NE(got, nullptr) << key;
    EXPECT_EQ(*got, value) << key << ": rosparam gives " << core::FormatValue(*got) << " (" << core::TypeName(core::TypeOf(*got))
                           << "), LoadParamFile " << core::FormatValue(value) << " (" << core::TypeName(core::TypeOf(value))
                           << ")";
  }
}

core::ParamMap FromFile(const std::string& relative) {
  core::Result<core::ParamMap> params = core::LoadParamFile(test::SourcePath(relative));
  EXPECT_TRUE(params.ok()) << params.error();
  return params.ok() ? params.value() : core::ParamMap();
}

core::ParamMap PrivateParams() {
  core::Result<core::ParamMap> params = ParamMapFromNodeHandle(ros::NodeHandle("~"));
  EXPECT_TRUE(params.ok()) << params.error();
  return params.ok() ? params.value() : core::ParamMap();
}

TEST(ParamLoaderRos, RosparamAndLoadParamFileTypeEveryScalarAlike) {
  ExpectSameTree(Section(PrivateParams(), "yaml11"), FromFile("test/data/params_yaml11.yaml"));
}

TEST(ParamLoaderRos, ShippedConfigGivesTheSameTreeThroughRosparam) {
  ExpectSameTree(Section(PrivateParams(), "grid"), Section(FromFile("config/offline_mapper.yaml"), "grid"));
}

TEST(ParamLoaderRos, TypedOptionsLoadFromThePrivateNamespace) {
  core::Result<core::GridOptions> options = LoadOptions<core::GridOptions>(ros::NodeHandle("~"), "grid");
  ASSERT_TRUE(options.ok()) << options.error();
  EXPECT_EQ(options.value().resolution, 0.05);
  EXPECT_EQ(options.value().free_threshold, 0.196);
}

TEST(ParamLoaderRos, MisspeltNameIsRejectedWithTheNamespace) {
  core::Result<core::GridOptions> options = LoadOptions<core::GridOptions>(ros::NodeHandle("~"), "misspelt/grid");
  ASSERT_FALSE(options.ok());
  EXPECT_EQ(options.error(),
            "/param_probe: unknown parameter 'misspelt/grid/resolutoin' (did you mean 'misspelt/grid/resolution'?)");
}

TEST(ParamLoaderRos, EmptyNamespaceGivesDefaults) {
  core::Result<core::GridOptions> options = LoadOptions<core::GridOptions>(ros::NodeHandle("~nothing_here"));
  ASSERT_TRUE(options.ok()) << options.error();
  EXPECT_EQ(options.value().resolution, 0.05);
}

}  // namespace
}  // namespace sar_slam::ros_bridge

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "param_probe");
  return RUN_ALL_TESTS();
}
