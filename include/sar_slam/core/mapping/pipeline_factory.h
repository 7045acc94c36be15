// Builds a mapping pipeline by name from a parameter tree, so offline_mapper and the nodes choose
// pipelines the same way.
#pragma once

#include "sar_slam/core/common/params.h"
#include "sar_slam/core/common/status.h"
#include "sar_slam/core/mapping/pipeline.h"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace sar_slam::core {

/// The names CreatePipeline accepts.
std::vector<std::string> PipelineNames();

/// The pipeline called `name`, configured from `params` (the whole --config file: each pipeline
/// reads its own sections and refuses keys it does not know). `seed` drives every random choice the
/// pipeline makes, so the same seed gives the same result.
/// @return the pipeline, or every problem found (unknown name, bad or unknown parameters).
Result<std::shared_ptr<MappingPipeline>> CreatePipeline(const std::string& name, const ParamMap& params,
                                                        std::uint64_t seed);

/// The options a pipeline reads, with their defaults; empty for an unknown name.
std::vector<DeclaredOption> PipelineOptions(const std::string& name);

/// The documented options (name, type, default, range) of a pipeline, for --help; "" for an unknown name.
std::string DescribePipelineOptions(const std::string& name);

}  // namespace sar_slam::core
