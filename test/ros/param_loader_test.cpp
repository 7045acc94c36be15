// The rosparam side of parameter loading, without a master: XmlRpcValues built by hand as
// ros::param::get returns them for a namespace.
#include "sar_slam/ros/param_loader.h"

#include "sar_slam/core/grid/grid_options.h"

#include <gtest/gtest.h>

#include <ctime>
#include <string>
#include <vector>

namespace sar_slam::ros_bridge {
namespace {

using core::ParamList;
using core::ParamValue;
using Strings = std::vector<std::string>;

XmlRpc::XmlRpcValue Array(const std::vector<XmlRpc::XmlRpcValue>& elements) {
  XmlRpc::XmlRpcValue array;
  array.setSize(static_cast<int>(elements.size()));
  for (std::size_t i = 0; i < elements.size(); ++i) array[static_cast<int>(i)] = elements[i];
  return array;
}

Strings Problems(const XmlRpc::XmlRpcValue& value) {
  core::Result<core::ParamMap> params = ParamMapFromXmlRpc(value);
  EXPECT_FALSE(params.ok());
  return params.status().problems();
}

TEST(ParamLoader, StructsFlattenWithSlashesAndScalarsKeepTheirTypes) {
  XmlRpc::XmlRpcValue root;
  root["grid"]["resolution"] = 0.1;
  root["grid"]["fixed_size"] = true;
  root["grid"]["bounds"]["cells"] = 400;
  root["frame"] = XmlRpc::XmlRpcValue(std::string("map"));
  root["weights"] = Array({XmlRpc::XmlRpcValue(1), XmlRpc::XmlRpcValue(2.5)});
  root["empty_list"] = Array({});

  core::Result<core::ParamMap> params = ParamMapFromXmlRpc(root);
  ASSERT_TRUE(params.ok()) << params.error();
  EXPECT_EQ(params.value().KeysUnder(""),
            (Strings{"empty_list", "frame", "grid/bounds/cells", "grid/fixed_size", "grid/resolution", "weights"}));
  EXPECT_EQ(*params.value().Find("grid/resolution"), ParamValue(0.1));
  EXPECT_EQ(*params.value().Find("grid/fixed_size"), ParamValue(true));
  EXPECT_EQ(*params.value().Find("grid/bounds/cells"), ParamValue(std::int64_t{400}));
  EXPECT_EQ(*params.value().Find("frame"), ParamValue(std::string("map")));
  EXPECT_EQ(*params.value().Find("weights"), ParamValue(ParamList{1.0, 2.5}));
  EXPECT_EQ(*params.value().Find("empty_list"), ParamValue(ParamList{}));
}

TEST(ParamLoader, UnsetNamespaceIsAnEmptyMap) {
  core::Result<core::ParamMap> params = ParamMapFromXmlRpc(XmlRpc::XmlRpcValue());
  ASSERT_TRUE(params.ok()) << params.error();
  EXPECT_TRUE(params.value().empty());
}

TEST(ParamLoader, ValuesOptionsCannotHoldAreReportedTogether) {
  XmlRpc::XmlRpcValue root;
  root["mixed"] = Array({XmlRpc::XmlRpcValue(1.0), XmlRpc::XmlRpcValue(std::string("x"))});
  root["nested"] = Array({Array({XmlRpc::XmlRpcValue(1)})});
  std::tm stamp{};
  root["when"] = XmlRpc::XmlRpcValue(&stamp);
  char bytes[2] = {1, 2};
  root["blob"] = XmlRpc::XmlRpcValue(bytes, 2);
  root["ok"] = 1.0;
  EXPECT_EQ(Problems(root),
            (Strings{"parameter 'blob' has the XML-RPC type base64, which options cannot hold",
                     "parameter 'mixed' must be a list of numbers; element 1 is string",
                     "parameter 'nested' must be a list of numbers; element 0 is array",
                     "parameter 'when' has the XML-RPC type dateTime, which options cannot hold"}));
}

TEST(ParamLoader, TopLevelMustBeANamespace) {
  EXPECT_EQ(Problems(XmlRpc::XmlRpcValue(3.0)),
            Strings{"the parameters must be a namespace (struct), got a single double"});
}

TEST(ParamLoader, EmptyMemberNameIsAnError) {
  XmlRpc::XmlRpcValue root;
  root["grid"][""] = 1;
  EXPECT_EQ(Problems(root), Strings{"a parameter under 'grid' has an empty name"});
}

TEST(ParamLoader, RosparamTreeLoadsTypedOptionsLikeYaml) {
  // rosparam stores `resolution: 1` as an int: promoted to the double the option is.
  XmlRpc::XmlRpcValue root;
  root["grid"]["resolution"] = 1;
  root["grid"]["fixed_size"] = true;
  core::Result<core::ParamMap> params = ParamMapFromXmlRpc(root);
  ASSERT_TRUE(params.ok()) << params.error();
  core::Result<core::GridOptions> options = core::LoadOptions<core::GridOptions>(params.value(), "grid");
  ASSERT_TRUE(options.ok()) << options.error();
  EXPECT_EQ(options.value().resolution, 1.0);
  EXPECT_TRUE(options.value().fixed_size);
  EXPECT_EQ(options.value().log_odds_hit, 0.85);
}

TEST(ParamLoader, MisspeltRosparamNameIsRejectedAndPrefixedWithTheNamespace) {
  XmlRpc::XmlRpcValue root;
  root["grid"]["resolutoin"] = 0.1;
  root["grid"]["log_odds_hit"] = XmlRpc::XmlRpcValue(std::string("high"));
  core::Result<core::ParamMap> params = ParamMapFromXmlRpc(root);
  ASSERT_TRUE(params.ok()) << params.error();
  core::Result<core::GridOptions> options = core::LoadOptions<core::GridOptions>(params.value(), "grid");
  ASSERT_FALSE(options.ok());
  EXPECT_EQ(InNamespace("/dpslam", options.status()).problems(),
            (Strings{"/dpslam: parameter 'grid/log_odds_hit' must be a double, got string 'high': log-odds added to "
                     "the end cell of a hit",
                     "/dpslam: unknown parameter 'grid/resolutoin' (did you mean 'grid/resolution'?)"}));
}

}  // namespace
}  // namespace sar_slam::ros_bridge
