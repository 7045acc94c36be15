#include "sar_slam/core/mapping/pipeline_factory.h"

#include "sar_slam/core/mapping/odometry_pipeline.h"

namespace sar_slam::core {

std::vector<std::string> PipelineNames() { return {"odometry"}; }

Result<std::shared_ptr<MappingPipeline>> CreatePipeline(const std::string& name, const ParamMap& params,
                                                        std::uint64_t /*seed*/) {
  if (name == "odometry") {
    Result<OdometryPipelineOptions> options = LoadOptions<OdometryPipelineOptions>(params, "");
    if (!options.ok()) return options.status();
    return std::shared_ptr<MappingPipeline>(std::make_shared<OdometryPipeline>(options.value()));
  }
  std::string known;
  for (const std::string& n : PipelineNames()) known += (known.empty() ? "" : ", ") + n;
  return Status::Error("unknown pipeline '" + name + "' (known: " + known + ")");
}

std::string DescribePipelineOptions(const std::string& name) {
  if (name == "odometry") return OdometryPipelineOptions::Schema().Describe();
  return "";
}

}  // namespace sar_slam::core
