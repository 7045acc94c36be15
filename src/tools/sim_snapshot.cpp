// sim_snapshot: renders what the simulated robot sees at a scene's start pose (or another pose):
// the stereo pair side by side, and how many SIFT keypoints each image gives, for inspecting a
// scene and for the issue notes.
//   sim_snapshot --scene SCENE.yaml --out PREFIX [--pose X Y YAW] [--robot pioneer3dx|crawler]
// writes PREFIX_stereo.png (left | right).
#include "sar_slam/core/io/text_fields.h"
#include "sar_slam/core/sim/simulator.h"

#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdio>
#include <iostream>
#include <string>

int main(int argc, char** argv) {
  constexpr char kUsage[] =
      "usage: sim_snapshot --scene SCENE.yaml --out PREFIX [--pose X Y YAW] [--robot pioneer3dx|crawler]\n";
  std::string scene_path, out, robot = "pioneer3dx";
  bool have_pose = false;
  sar_slam::core::Pose2D pose;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--scene" && i + 1 < argc) {
      scene_path = argv[++i];
    } else if (arg == "--out" && i + 1 < argc) {
      out = argv[++i];
    } else if (arg == "--robot" && i + 1 < argc) {
      robot = argv[++i];
    } else if (arg == "--pose" && i + 3 < argc) {
      double xyt[3];
      for (int k = 0; k < 3; ++k) {
        if (sar_slam::core::ParseReal(argv[i + 1 + k], &xyt[k]) != sar_slam::core::FieldParse::kOk) {
          std::cerr << "sim_snapshot: --pose needs three numbers\n" << kUsage;
          return 2;
        }
      }
      pose = sar_slam::core::Pose2D(xyt[0], xyt[1], xyt[2]);
      have_pose = true;
      i += 3;
    } else {
      std::cerr << "sim_snapshot: unexpected argument '" << arg << "'\n" << kUsage;
      return 2;
    }
  }
  if (scene_path.empty() || out.empty()) {
    std::cerr << kUsage;
    return 2;
  }
  auto scene = sar_slam::core::LoadScene(scene_path);
  if (!scene.ok()) {
    std::cerr << "sim_snapshot: " << scene.error() << "\n";
    return 1;
  }
  if (have_pose) scene.value().start = pose;
  sar_slam::core::SimulatorOptions options;
  options.robot = robot;
  const sar_slam::core::Status valid = options.Validate();
  if (!valid.ok()) {
    std::cerr << "sim_snapshot: " << valid.message() << "\n";
    return 2;
  }
  sar_slam::core::Simulator sim(scene.value(), options);
  const sar_slam::core::StereoPair pair = sim.Stereo();
  cv::Mat both;
  cv::hconcat(pair.left, pair.right, both);
  const std::string path = out + "_stereo.png";
  if (!cv::imwrite(path, both)) {
    std::cerr << "sim_snapshot: cannot write " << path << "\n";
    return 1;
  }
  auto sift = cv::SIFT::create();
  std::vector<cv::KeyPoint> left, right;
  cv::Mat grey;
  cv::cvtColor(pair.left, grey, cv::COLOR_BGR2GRAY);
  sift->detect(grey, left);
  cv::cvtColor(pair.right, grey, cv::COLOR_BGR2GRAY);
  sift->detect(grey, right);
  std::printf("sim_snapshot: %s at %s: %s (SIFT keypoints left %zu, right %zu)\n", scene.value().name.c_str(),
              (std::to_string(sim.robot().truth().x) + ", " + std::to_string(sim.robot().truth().y)).c_str(),
              path.c_str(), left.size(), right.size());
  return 0;
}
