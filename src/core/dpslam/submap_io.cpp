#include "sar_slam/core/dpslam/submap_io.h"

#include "sar_slam/core/grid/map_io.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace sar_slam::core {

namespace {

std::string Number(double value) {
  if (!std::isfinite(value)) throw SubmapIoError("submaps.json: refusing to write a non-finite value");
  std::ostringstream out;
  out << std::setprecision(17) << value;
  return out.str();
}

std::string PoseJson(const Pose2D& pose) {
  return "\"x\": " + Number(pose.x) + ", \"y\": " + Number(pose.y) + ", \"theta\": " + Number(pose.theta);
}

std::string StampedJson(const StampedPose2D& pose) {
  return "{\"stamp\": " + Number(pose.stamp) + ", " + PoseJson(pose.pose) + "}";
}

std::string GridName(std::uint32_t id) {
  char name[32];
  std::snprintf(name, sizeof(name), "submaps/%03u", id);
  return name;
}

double Field(const YAML::Node& node, const std::string& key, const std::string& where) {
  const YAML::Node value = node[key];
  if (!value || !value.IsScalar()) throw SubmapIoError(where + ": missing number '" + key + "'");
  try {
    return value.as<double>();
  } catch (const YAML::Exception&) {
    throw SubmapIoError(where + ": '" + key + "' is not a number");
  }
}

Pose2D ReadPose(const YAML::Node& node, const std::string& where) {
  if (!node || !node.IsMap()) throw SubmapIoError(where + ": missing object");
  return {Field(node, "x", where), Field(node, "y", where), Field(node, "theta", where)};
}

StampedPose2D ReadStamped(const YAML::Node& node, const std::string& where) {
  const Pose2D pose = ReadPose(node, where);
  return {Field(node, "stamp", where), pose};
}

}  // namespace

SubmapRecord ToRecord(const Submap& submap) {
  SubmapRecord record;
  record.id = submap.id;
  record.scans = submap.trajectory.size();
  record.start = submap.start;
  record.end = submap.end;
  record.relative = submap.relative();
  record.covariance = submap.relative_covariance;
  record.grid_yaml = GridName(submap.id) + ".yaml";
  return record;
}

void WriteSubmaps(const std::string& folder, const std::vector<Submap>& submaps) {
  std::error_code ec;
  std::filesystem::create_directories(folder + "/submaps", ec);
  if (ec) throw SubmapIoError("cannot create '" + folder + "/submaps': " + ec.message());
  std::ostringstream json;
  json << "{\n  \"submaps\": [";
  for (std::size_t i = 0; i < submaps.size(); ++i) {
    const SubmapRecord r = ToRecord(submaps[i]);
    SaveMap(submaps[i].grid, folder + "/" + GridName(r.id));
    json << (i == 0 ? "" : ",") << "\n    {\"id\": " << r.id << ", \"scans\": " << r.scans
         << ",\n     \"start\": " << StampedJson(r.start) << ",\n     \"end\": " << StampedJson(r.end)
         << ",\n     \"relative\": {" << PoseJson(r.relative) << "},\n     \"covariance\": [";
    for (int k = 0; k < 9; ++k) json << (k == 0 ? "" : ", ") << Number(r.covariance(k / 3, k % 3));
    json << "],\n     \"grid\": \"" << r.grid_yaml << "\"}";
  }
  json << (submaps.empty() ? "" : "\n  ") << "]\n}\n";
  const std::string path = folder + "/submaps.json";
  std::ofstream out(path);
  out << json.str();
  out.close();
  if (!out) throw SubmapIoError("cannot write '" + path + "'");
}

std::vector<SubmapRecord> ReadSubmapsJson(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw SubmapIoError("cannot read '" + path + "'");
  } catch (const YAML::Exception& e) {
    throw SubmapIoError(path + ": not valid JSON: " + e.what());
  }
  const YAML::Node list = root["submaps"];
  if (!list || !list.IsSequence()) throw SubmapIoError(path + ": no 'submaps' list");
  std::vector<SubmapRecord> records;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YAML::Node node = list[i];
    const std::string where = path + ": submaps[" + std::to_string(i) + "]";
    SubmapRecord r;
    r.id = static_cast<std::uint32_t>(Field(node, "id", where));
    r.scans = static_cast<std::size_t>(Field(node, "scans", where));
    r.start = ReadStamped(node["start"], where + ".start");
    r.end = ReadStamped(node["end"], where + ".end");
    r.relative = ReadPose(node["relative"], where + ".relative");
    const YAML::Node cov = node["covariance"];
    if (!cov || !cov.IsSequence() || cov.size() != 9) throw SubmapIoError(where + ": 'covariance' must list 9 numbers");
    for (int k = 0; k < 9; ++k) {
      try {
        r.covariance(k / 3, k % 3) = cov[k].as<double>();
      } catch (const YAML::Exception&) {
        throw SubmapIoError(where + ": covariance[" + std::to_string(k) + "] is not a number");
      }
    }
    if (node["grid"] && node["grid"].IsScalar()) r.grid_yaml = node["grid"].as<std::string>();
    records.push_back(r);
  }
  return records;
}

}  // namespace sar_slam::core
