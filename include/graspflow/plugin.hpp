// Plugin descriptor: one per shared library, exported through Boost.DLL.
//
// A plugin .so ends with exactly one GRASPFLOW_PLUGIN(...) listing its node types. The loader
// first calls the exported ABI function (plain int, safe whatever the library was built against),
// refuses the library on a mismatch, and only then reads the descriptor. There are no static
// initialiser registries: what a library offers is exactly what its descriptor lists.
#pragma once

#include <boost/dll/alias.hpp>
#include <memory>
#include <string>
#include <vector>

#include "graspflow/contract.hpp"
#include "graspflow/node.hpp"

// Bump whenever a public header changes in a way that breaks binary compatibility
// (layout of Packet, Contract, NodeContext, PluginInfo...).
#define GRASPFLOW_ABI_VERSION 2

namespace graspflow {

struct NodeType {
  std::string name;           // the `type:` used in graphs
  Contract (*describe)();     // the node's static contract
  std::unique_ptr<Node> (*create)();
};

struct PluginInfo {
  int abi_version = 0;
  std::string name;
  std::string version;
  std::vector<NodeType> nodes;
};

using PluginAbiFn = int();
using PluginInfoFn = const PluginInfo&();

template <class N>
std::unique_ptr<Node> create_node() {
  return std::make_unique<N>();
}

}  // namespace graspflow

// One node type of a plugin: GRASPFLOW_NODE(ClassName, "type_name").
#define GRASPFLOW_NODE(Class, type_name) \
  ::graspflow::NodeType { type_name, &Class::describe, &::graspflow::create_node<Class> }

// The plugin's descriptor: GRASPFLOW_PLUGIN("name", "version", GRASPFLOW_NODE(...), ...).
#define GRASPFLOW_PLUGIN(plugin_name, plugin_version, ...)                                     \
  namespace graspflow_plugin_detail {                                                          \
  int abi_version() { return GRASPFLOW_ABI_VERSION; }                                          \
  const ::graspflow::PluginInfo& plugin_info() {                                               \
    static const ::graspflow::PluginInfo info{GRASPFLOW_ABI_VERSION, plugin_name, plugin_version, \
                                              {__VA_ARGS__}};                                  \
    return info;                                                                               \
  }                                                                                            \
  }                                                                                            \
  BOOST_DLL_ALIAS(graspflow_plugin_detail::abi_version, graspflow_abi)                         \
  BOOST_DLL_ALIAS(graspflow_plugin_detail::plugin_info, graspflow_plugin)
