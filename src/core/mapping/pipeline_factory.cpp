#include "sar_slam/core/mapping/pipeline_factory.h"

#include "sar_slam/core/mapping/dpslam_pipeline.h"
#include "sar_slam/core/mapping/hierarchical_dpslam_pipeline.h"
#include "sar_slam/core/mapping/odometry_pipeline.h"

namespace sar_slam::core {

namespace {

// The sections a --config file may hold; each pipeline reads the ones it needs, and a key outside
// all of them is a misspelling.
const std::vector<std::string> kSections = {"grid", "dpslam", "submap", "hierarchical"};

}  // namespace

std::vector<std::string> PipelineNames() { return {"odometry", "dpslam"}; }

Result<std::shared_ptr<MappingPipeline>> CreatePipeline(const std::string& name, const ParamMap& params,
                                                        std::uint64_t seed) {
  // Every section is checked whichever pipeline runs, so a misspelt key is reported even in a
  // section the chosen pipeline does not read.
  Status status = RejectKeysOutside(params, kSections);
  Result<GridOptions> grid = LoadOptions<GridOptions>(params, "grid");
  if (!grid.ok()) status.Add(grid.status());
  Result<DpSlamOptions> dpslam = LoadOptions<DpSlamOptions>(params, "dpslam");
  if (!dpslam.ok()) status.Add(dpslam.status());
  Result<SubmapOptions> submap = LoadOptions<SubmapOptions>(params, "submap");
  if (!submap.ok()) status.Add(submap.status());
  Result<HierarchicalDpSlamOptions> hierarchical = LoadOptions<HierarchicalDpSlamOptions>(params, "hierarchical");
  if (!hierarchical.ok()) status.Add(hierarchical.status());
  const bool known = name == "odometry" || name == "dpslam";
  if (known && !status.ok()) return status;
  if (name == "odometry") return std::shared_ptr<MappingPipeline>(std::make_shared<OdometryPipeline>(grid.value()));
  if (name == "dpslam" && hierarchical.value().enabled) {
    // A parameter, not a pipeline name: the hierarchy is a way of running DP-SLAM, and whatever
    // loads the dpslam section (offline_mapper, the dpslam node) switches it the same way.
    return std::shared_ptr<MappingPipeline>(
        std::make_shared<HierarchicalDpSlamPipeline>(dpslam.value(), hierarchical.value(), seed, submap.value()));
  }
  if (name == "dpslam") {
    return std::shared_ptr<MappingPipeline>(std::make_shared<DpSlamPipeline>(dpslam.value(), seed, submap.value()));
  }
  std::string names;
  for (const std::string& n : PipelineNames()) names += (names.empty() ? "" : ", ") + n;
  return Status::Error("unknown pipeline '" + name + "' (known: " + names + ")");
}

std::vector<DeclaredOption> PipelineOptions(const std::string& name) {
  if (name == "odometry") return GridOptions::Schema().Declared("grid");
  if (name != "dpslam") return {};
  std::vector<DeclaredOption> out = DpSlamOptions::Schema().Declared("dpslam");
  for (std::vector<DeclaredOption> part :
       {SubmapOptions::Schema().Declared("submap"), HierarchicalDpSlamOptions::Schema().Declared("hierarchical")}) {
    out.insert(out.end(), part.begin(), part.end());
  }
  return out;
}

std::string DescribePipelineOptions(const std::string& name) {
  const std::vector<DeclaredOption> options = PipelineOptions(name);
  return options.empty() ? "" : DescribeOptions(options);
}

}  // namespace sar_slam::core
