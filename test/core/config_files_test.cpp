// Every shipped config/*.yaml is loaded and validated against the options of the program that
// reads it (cartographer_ros configuration_files_test): a new config file must be registered in
// ConfigLoaders(), or this test fails.
#include "sar_slam/core/common/params.h"
#include "sar_slam/core/dpslam/dpslam_node_options.h"
#include "sar_slam/core/mapping/pipeline_factory.h"

#include "../support/datasets.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace sar_slam::core {
namespace {

using ConfigLoader = std::function<Status(const ParamMap&)>;

// File name in config/ -> how the program that reads it loads it.
const std::map<std::string, ConfigLoader>& ConfigLoaders() {
  static const std::map<std::string, ConfigLoader> loaders = {
      // dpslam_node loads the file into its private namespace (launch/dpslam.launch).
      {"dpslam.yaml", [](const ParamMap& params) { return LoadOptions<DpSlamNodeOptions>(params, "").status(); }},
      // offline_mapper --config: each pipeline is built from the whole file, as the tool does.
      {"offline_mapper.yaml",
       [](const ParamMap& params) {
         Status status;
         for (const std::string& name : PipelineNames()) {
           Result<std::shared_ptr<MappingPipeline>> pipeline = CreatePipeline(name, params, 0);
           if (pipeline.ok()) continue;
           for (const std::string& problem : pipeline.status().problems()) status.Add("pipeline " + name + ": " + problem);
         }
         return status;
       }},
  };
  return loaders;
}

std::vector<std::string> ShippedYamlFiles() {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(test::SourcePath("config"))) {
    if (entry.is_regular_file() && entry.path().extension() == ".yaml") names.push_back(entry.path().filename());
  }
  std::sort(names.begin(), names.end());
  return names;
}

TEST(ConfigFiles, EveryShippedYamlLoadsAndValidates) {
  const std::vector<std::string> names = ShippedYamlFiles();
  ASSERT_FALSE(names.empty()) << "no config/*.yaml found under " << test::SourcePath("config");
  for (const std::string& name : names) {
    SCOPED_TRACE(name);
    const auto loader = ConfigLoaders().find(name);
    if (loader == ConfigLoaders().end()) {
      ADD_FAILURE() << "config/" << name << " has no loader: register it in ConfigLoaders() of " << __FILE__;
      continue;
    }
    Result<ParamMap> params = LoadParamFile(test::SourcePath("config/" + name));
    ASSERT_TRUE(params.ok()) << params.error();
    EXPECT_FALSE(params.value().empty()) << "config/" << name << " sets nothing";
    const Status status = loader->second(params.value());
    EXPECT_TRUE(status.ok()) << "config/" << name << ":\n" << status.message();
  }
}

TEST(ConfigFiles, EveryRegisteredLoaderHasItsFile) {
  const std::vector<std::string> names = ShippedYamlFiles();
  for (const auto& [name, loader] : ConfigLoaders()) {
    EXPECT_NE(std::find(names.begin(), names.end(), name), names.end()) << "config/" << name << " is registered but missing";
  }
}

// The options each file sets, with the defaults of the structs that read them: for
// offline_mapper.yaml, those of every pipeline (the loader above builds each from the whole file).
std::vector<DeclaredOption> DeclaredOptionsOf(const std::string& name) {
  if (name == "dpslam.yaml") return DpSlamNodeOptions::Schema().Declared();
  std::vector<DeclaredOption> out;
  for (const std::string& pipeline : PipelineNames()) {
    for (const DeclaredOption& option : PipelineOptions(pipeline)) out.push_back(option);
  }
  return out;
}

// Both files say "the values below are the defaults". offline_mapper without --config and a node
// started without the file use the structs' defaults, so a value that differs in the file means
// the benchmarks and the shipped launch run different filters (the local matcher's prior did,
// from 8070a8d to this test).
TEST(ConfigFiles, EveryValueInAShippedYamlIsTheDefault) {
  for (const std::string& name : ShippedYamlFiles()) {
    SCOPED_TRACE(name);
    Result<ParamMap> params = LoadParamFile(test::SourcePath("config/" + name));
    ASSERT_TRUE(params.ok()) << params.error();
    int compared = 0;
    for (const DeclaredOption& option : DeclaredOptionsOf(name)) {
      const ParamValue* value = params.value().Find(option.key);
      if (value == nullptr || option.info.required) continue;
      ++compared;
      // Converted as the loaders convert it (a YAML 30 where a double is declared is 30.0).
      Status status;
      const std::optional<ParamValue> converted = params_detail::Convert(option.info, option.key, *value, &status);
      ASSERT_TRUE(converted.has_value()) << status.message();
      EXPECT_TRUE(*converted == option.info.default_value)
          << "config/" << name << " sets " << option.key << ": " << FormatValue(*value) << ", the default is "
          << FormatValue(option.info.default_value);
    }
    EXPECT_GT(compared, 20) << "config/" << name << ": too few options compared; is DeclaredOptionsOf() up to date?";
  }
}

// The loaders are strict: a misspelt key or section in a shipped file would fail
// EveryShippedYamlLoadsAndValidates.
TEST(ConfigFiles, OfflineMapperLoaderRejectsMisspeltKeysAndSections) {
  ParamMap params;
  params.Set("grid/resolutoin", 0.05);
  params.Set("gird/resolution", 0.05);
  EXPECT_EQ(ConfigLoaders().at("offline_mapper.yaml")(params).problems(),
            (std::vector<std::string>{
                "pipeline odometry: unknown parameter 'gird/resolution' (did you mean 'grid/resolution'?)",
                "pipeline odometry: unknown parameter 'grid/resolutoin' (did you mean 'grid/resolution'?)",
                "pipeline dpslam: unknown parameter 'gird/resolution' (did you mean 'grid/resolution'?)",
                "pipeline dpslam: unknown parameter 'grid/resolutoin' (did you mean 'grid/resolution'?)"}));
}

TEST(ConfigFiles, DpSlamLoaderRejectsMisspeltKeysAndNamesOutOfRangeValues) {
  ParamMap params;
  params.Set("dpslam/particels", std::int64_t{10});
  params.Set("transform_publish_period", 0.2);
  EXPECT_EQ(ConfigLoaders().at("dpslam.yaml")(params).problems(),
            (std::vector<std::string>{
                "parameter 'transform_publish_period' = 0.2 is out of range (0, 0.05]: period of the map -> odom "
                "broadcast, s (20 Hz or faster)",
                "unknown parameter 'dpslam/particels' (did you mean 'dpslam/particles'?)"}));
}

}  // namespace
}  // namespace sar_slam::core
