// Locating the shared real-data sets from tests.
//
// The datasets live outside the repository (../shared/datasets); the Makefile exports their
// absolute path as SAR_SLAM_DATASETS. A test that needs a missing dataset skips with a message,
// except under CI=true, where a skipped real-data test must not look like a pass: it fails.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <string>

namespace sar_slam::test {

/// Absolute path of DATASETS/relative, or "" when SAR_SLAM_DATASETS is unset or the file is absent.
inline std::string DatasetPath(const std::string& relative) {
  const char* root = std::getenv("SAR_SLAM_DATASETS");
  if (root == nullptr || *root == '\0') return "";
  const std::string path = std::string(root) + "/" + relative;
  return std::ifstream(path).good() ? path : "";
}

inline bool RunningInCi() {
  const char* ci = std::getenv("CI");
  return ci != nullptr && std::string(ci) == "true";
}

/// Path of a file in the source tree (config/, urdf/, bags/, test/data/).
inline std::string SourcePath(const std::string& relative) {
  return std::string(SAR_SLAM_SOURCE_DIR) + "/" + relative;
}

}  // namespace sar_slam::test

/// Declares `var` as the dataset's path, or skips (fails under CI=true) when it is missing.
#define SAR_SLAM_REQUIRE_DATASET(var, relative)                                              \
  const std::string var = ::sar_slam::test::DatasetPath(relative);                          \
  if (var.empty()) {                                                                         \
    if (::sar_slam::test::RunningInCi()) {                                                   \
      FAIL() << "dataset " << (relative) << " not found under SAR_SLAM_DATASETS (CI=true)"; \
    }                                                                                        \
    GTEST_SKIP() << "dataset " << (relative)                                                 \
                 << " not found: set SAR_SLAM_DATASETS to ../shared/datasets";               \
  }
