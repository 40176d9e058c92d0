// Plugin descriptor: one per shared library, exported through Boost.DLL.
//
// A plugin .so ends with exactly one GRASPFLOW_PLUGIN(...) listing its node types
// (GRASPFLOW_NODE) and resource types (GRASPFLOW_RESOURCE, see resource.hpp). The loader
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
#include "graspflow/resource.hpp"

// Bump whenever a public header changes in a way that breaks binary compatibility
// (layout of Packet, Contract, NodeContext, PluginInfo...).
#define GRASPFLOW_ABI_VERSION 4

namespace graspflow {

struct NodeType {
  std::string name;           // the `type:` used in graphs
  Contract (*describe)();     // the node's static contract
  std::unique_ptr<Node> (*create)();
};

// A resource's object with the type its contract provides (TypeId::of<T>() of the shared_ptr<T>).
struct ResourceObject {
  std::shared_ptr<void> object;
  TypeId type;
};

struct ResourceType {
  std::string name;        // the `type:` used in a graph's resources
  Contract (*describe)();  // params, provides<T>(), resources it needs
  ResourceObject (*create)(ResourceContext& ctx);
};

// One entry of GRASPFLOW_PLUGIN's list: a node type or a resource type.
struct PluginEntry {
  PluginEntry(NodeType n) : node(std::move(n)) {}  // NOLINT: implicit by design
  PluginEntry(ResourceType r) : resource(std::move(r)), is_resource(true) {}  // NOLINT
  // A family of node types made by one function (e.g. one per message type).
  PluginEntry(std::vector<NodeType> g) : group(std::move(g)), is_group(true) {}  // NOLINT
  NodeType node{};
  ResourceType resource{};
  std::vector<NodeType> group;
  bool is_resource = false, is_group = false;
};

struct PluginInfo {
  int abi_version = 0;
  std::string name;
  std::string version;
  std::vector<NodeType> nodes;
  std::vector<ResourceType> resources;
};

inline PluginInfo make_plugin_info(std::string name, std::string version, std::vector<PluginEntry> entries) {
  PluginInfo info{GRASPFLOW_ABI_VERSION, std::move(name), std::move(version), {}, {}};
  for (auto& e : entries) {
    if (e.is_resource) info.resources.push_back(std::move(e.resource));
    else if (e.is_group) info.nodes.insert(info.nodes.end(), e.group.begin(), e.group.end());
    else info.nodes.push_back(std::move(e.node));
  }
  return info;
}

using PluginAbiFn = int();
using PluginInfoFn = const PluginInfo&();

template <class N>
std::unique_ptr<Node> create_node() {
  return std::make_unique<N>();
}

// R::create(ctx) returns std::shared_ptr<P>; the object is typed P (which should be what
// R::describe() declares with provides<P>(); the loader checks that they agree).
template <class R>
ResourceObject create_resource(ResourceContext& ctx) {
  auto object = R::create(ctx);
  using P = typename decltype(object)::element_type;
  return {std::shared_ptr<void>(std::move(object)), TypeId::of<std::remove_const_t<P>>()};
}

}  // namespace graspflow

// One node type of a plugin: GRASPFLOW_NODE(ClassName, "type_name").
#define GRASPFLOW_NODE(Class, type_name) \
  ::graspflow::NodeType { type_name, &Class::describe, &::graspflow::create_node<Class> }

// One resource type of a plugin: GRASPFLOW_RESOURCE(ClassName, "type_name").
#define GRASPFLOW_RESOURCE(Class, type_name) \
  ::graspflow::ResourceType { type_name, &Class::describe, &::graspflow::create_resource<Class> }

// The plugin's descriptor: GRASPFLOW_PLUGIN("name", "version", GRASPFLOW_NODE(...), GRASPFLOW_RESOURCE(...), ...).
#define GRASPFLOW_PLUGIN(plugin_name, plugin_version, ...)                                       \
  namespace graspflow_plugin_detail {                                                            \
  int abi_version() { return GRASPFLOW_ABI_VERSION; }                                            \
  const ::graspflow::PluginInfo& plugin_info() {                                                 \
    static const ::graspflow::PluginInfo info =                                                  \
        ::graspflow::make_plugin_info(plugin_name, plugin_version, {__VA_ARGS__});               \
    return info;                                                                                 \
  }                                                                                              \
  }                                                                                              \
  BOOST_DLL_ALIAS(graspflow_plugin_detail::abi_version, graspflow_abi)                         \
  BOOST_DLL_ALIAS(graspflow_plugin_detail::plugin_info, graspflow_plugin)
