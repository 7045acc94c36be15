#include "sar_slam/ros/param_loader.h"

#include <ros/param.h>

#include <utility>

namespace sar_slam::ros_bridge {
namespace {

std::string Quote(const std::string& text) { return "'" + text + "'"; }

const char* XmlRpcTypeName(XmlRpc::XmlRpcValue::Type type) {
  switch (type) {
    case XmlRpc::XmlRpcValue::TypeInvalid: return "unset";
    case XmlRpc::XmlRpcValue::TypeBoolean: return "boolean";
    case XmlRpc::XmlRpcValue::TypeInt: return "int";
    case XmlRpc::XmlRpcValue::TypeDouble: return "double";
    case XmlRpc::XmlRpcValue::TypeString: return "string";
    case XmlRpc::XmlRpcValue::TypeDateTime: return "dateTime";
    case XmlRpc::XmlRpcValue::TypeBase64: return "base64";
    case XmlRpc::XmlRpcValue::TypeArray: return "array";
    case XmlRpc::XmlRpcValue::TypeStruct: return "struct";
  }
  return "unknown";
}

void Flatten(const XmlRpc::XmlRpcValue& value, const std::string& key, core::ParamMap* params,
             core::Status* status) {
  switch (value.getType()) {
    case XmlRpc::XmlRpcValue::TypeStruct:
      for (const auto& [name, member] : value) {
        if (name.empty()) {
          status->Add("a parameter under " + (key.empty() ? std::string("the namespace") : Quote(key)) +
                      " has an empty name");
          continue;
        }
        Flatten(member, core::JoinKey(key, name), params, status);
      }
      return;
    case XmlRpc::XmlRpcValue::TypeBoolean:
      params->Set(key, static_cast<bool>(value));
      return;
    case XmlRpc::XmlRpcValue::TypeInt:
      params->Set(key, static_cast<std::int64_t>(static_cast<int>(value)));
      return;
    case XmlRpc::XmlRpcValue::TypeDouble:
      params->Set(key, static_cast<double>(value));
      return;
    case XmlRpc::XmlRpcValue::TypeString:
      params->Set(key, static_cast<const std::string&>(value));
      return;
    case XmlRpc::XmlRpcValue::TypeArray: {
      core::ParamList list;
      for (int i = 0; i < value.size(); ++i) {
        const XmlRpc::XmlRpcValue& element = value[i];
        if (element.getType() == XmlRpc::XmlRpcValue::TypeInt) {
          list.push_back(static_cast<double>(static_cast<int>(element)));
        } else if (element.getType() == XmlRpc::XmlRpcValue::TypeDouble) {
          list.push_back(static_cast<double>(element));
        } else {
          status->Add("parameter " + Quote(key) + " must be a list of numbers; element " + std::to_string(i) +
                      " is " + XmlRpcTypeName(element.getType()));
          return;
        }
      }
      params->Set(key, std::move(list));
      return;
    }
    case XmlRpc::XmlRpcValue::TypeInvalid:
    case XmlRpc::XmlRpcValue::TypeDateTime:
    case XmlRpc::XmlRpcValue::TypeBase64:
      status->Add("parameter " + Quote(key) + " has the XML-RPC type " + XmlRpcTypeName(value.getType()) +
                  ", which options cannot hold");
      return;
  }
}

}  // namespace

core::Result<core::ParamMap> ParamMapFromXmlRpc(const XmlRpc::XmlRpcValue& value) {
  core::ParamMap params;
  if (value.getType() == XmlRpc::XmlRpcValue::TypeInvalid) return params;
  if (value.getType() != XmlRpc::XmlRpcValue::TypeStruct) {
    return core::Status::Error(std::string("the parameters must be a namespace (struct), got a single ") +
                               XmlRpcTypeName(value.getType()));
  }
  core::Status status;
  Flatten(value, "", &params, &status);
  if (!status.ok()) return status;
  return params;
}

core::Status InNamespace(const std::string& ns, const core::Status& status) {
  core::Status prefixed;
  for (const std::string& problem : status.problems()) prefixed.Add(ns + ": " + problem);
  return prefixed;
}

core::Result<core::ParamMap> ParamMapFromNodeHandle(const ros::NodeHandle& nh) {
  XmlRpc::XmlRpcValue value;
  if (!ros::param::get(nh.getNamespace(), value)) return core::ParamMap();
  core::Result<core::ParamMap> params = ParamMapFromXmlRpc(value);
  if (!params.ok()) return InNamespace(nh.getNamespace(), params.status());
  return params;
}

}  // namespace sar_slam::ros_bridge
