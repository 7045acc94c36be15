// Typed options from the ROS parameter server: a node's private namespace becomes the same flat
// ParamMap an offline tool reads from YAML (core/common/params.h), so a node loads, checks and
// rejects its parameters exactly as the tools do.
//
//   ros::NodeHandle private_nh("~");
//   core::Result<DpSlamOptions> options = ros_bridge::LoadOptions<DpSlamOptions>(private_nh);
//   if (!options.ok()) { ROS_FATAL_STREAM(options.error()); return 1; }
#pragma once

#include "sar_slam/core/common/params.h"
#include "sar_slam/core/common/status.h"

#include <ros/node_handle.h>
#include <xmlrpcpp/XmlRpcValue.h>

#include <string>

namespace sar_slam::ros_bridge {

/// Flattens a parameter-server value into a ParamMap: struct members join with '/', booleans, ints,
/// doubles and strings keep their type, an array of numbers becomes a list of doubles.
/// @param value  usually the struct ros::param::get returns for a namespace; an invalid (unset)
///               value gives an empty map.
/// @return the map, or one problem per value it cannot hold (an array with anything but numbers,
///         a dateTime or base64 value, a struct member with an empty name, a non-struct top level).
core::Result<core::ParamMap> ParamMapFromXmlRpc(const XmlRpc::XmlRpcValue& value);

/// Every parameter under `nh`'s namespace (for ros::NodeHandle("~"), the node's private
/// parameters), keyed relative to it: ~grid/resolution becomes "grid/resolution". Needs a master.
/// @return the map (empty when nothing is set there), or the problems of ParamMapFromXmlRpc, each
///         prefixed with the namespace.
core::Result<core::ParamMap> ParamMapFromNodeHandle(const ros::NodeHandle& nh);

/// Prefixes every problem with `ns` ("/dpslam: parameter 'grid/resolution' ..."), so an operator
/// knows which node's parameters are wrong.
core::Status InNamespace(const std::string& ns, const core::Status& status);

/// The options `Options` (see core::LoadOptions) from the keys under `prefix` in `nh`'s namespace:
/// defaults applied, every value checked, unknown names rejected.
/// @return the options, or every problem, each prefixed with the namespace.
template <typename Options>
core::Result<Options> LoadOptions(const ros::NodeHandle& nh, const std::string& prefix = "") {
  core::Result<core::ParamMap> params = ParamMapFromNodeHandle(nh);
  if (!params.ok()) return params.status();
  core::Result<Options> options = core::LoadOptions<Options>(params.value(), prefix);
  if (!options.ok()) return InNamespace(nh.getNamespace(), options.status());
  return options;
}

}  // namespace sar_slam::ros_bridge
