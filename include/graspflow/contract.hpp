// Contract: what a node type declares about itself — typed inputs and outputs, parameters with
// defaults and docs — in one static `describe()` function. The loader reads contracts before any
// node is built, so a graph is validated completely before it runs.
#pragma once

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include "graspflow/packet.hpp"
#include "graspflow/params.hpp"

namespace graspflow {

struct PortSpec {
  std::string name;
  TypeId type;
  std::string doc;
  bool optional = false;  // inputs only: the node runs without it
  // Outputs only: what the node is for. Only a primary output left unconnected gets a load-time
  // warning (all outputs with `graspflow validate -W`): side outputs such as a debug image or a
  // sensor pose are often not needed.
  bool primary = false;
};

enum class OnError { Stop, Skip };

// Nodes that the loader puts into a graph, one type and one transport each:
//  - Send (one input, a sink) and Receive (one output, a source) carry an edge between two
//    processes of one graph (`process:` labels) in place of each crossing edge; both declare the
//    string `topic`, the int `queue` and the string `policy` (block | latest) parameters;
//  - Record (one input) writes what an output port sends to a log file (`run --record`): string
//    `topic` and a resource parameter `bag` (the loader adds the writer resource, whose type
//    provides what `bag` names and takes a string `path`);
//  - Replay (one output, a source) sends what a log file holds for a topic in place of a source
//    (`graspflow replay`): string `topic` and string `bag` (the file).
enum class BridgeRole { None, Send, Receive, Record, Replay };

class Contract {
 public:
  explicit Contract(std::string doc = {}) : doc_(std::move(doc)) {}

  template <class T>
  Contract& input(std::string name, std::string doc) {
    inputs_.push_back({std::move(name), TypeId::of<T>(), std::move(doc), false});
    return *this;
  }
  template <class T>
  Contract& optional_input(std::string name, std::string doc) {
    inputs_.push_back({std::move(name), TypeId::of<T>(), std::move(doc), true});
    return *this;
  }
  template <class T>
  Contract& output(std::string name, std::string doc) {
    outputs_.push_back({std::move(name), TypeId::of<T>(), std::move(doc), false, false});
    return *this;
  }
  template <class T>
  Contract& primary_output(std::string name, std::string doc) {
    outputs_.push_back({std::move(name), TypeId::of<T>(), std::move(doc), false, true});
    return *this;
  }

  // A parameter naming a resource of the graph that provides T (resource.hpp), e.g.
  // c.resource<sim::World>("world", "world", "the simulated cell"): the loader checks that it
  // exists and provides T; the node gets it with ctx.resource<T>("world").
  template <class T>
  ParamSpec& resource(std::string name, std::string default_resource, std::string doc) {
    ParamSpec& spec = param<std::string>(std::move(name), std::move(default_resource), std::move(doc));
    spec.resource = TypeId::of<T>();
    return spec;
  }
  template <class T>
  ParamSpec& required_resource(std::string name, std::string doc) {
    ParamSpec& spec = required_param<std::string>(std::move(name), std::move(doc));
    spec.resource = TypeId::of<T>();
    return spec;
  }

  // Resource types only: the C++ type of the object create() returns.
  template <class T>
  Contract& provides() {
    provides_ = TypeId::of<T>();
    return *this;
  }
  TypeId provided() const { return provides_; }

  // A parameter with a default value.
  template <class T>
  ParamSpec& param(std::string name, T default_value, std::string doc) {
    using Traits = ParamTraits<T>;
    ParamSpec spec;
    spec.name = std::move(name);
    spec.type = Traits::type;
    spec.default_value = ParamValue(static_cast<typename Traits::Stored>(to_stored(default_value)));
    spec.doc = std::move(doc);
    params_.push_back(std::move(spec));
    return params_.back();
  }
  // A parameter the graph must set.
  template <class T>
  ParamSpec& required_param(std::string name, std::string doc) {
    ParamSpec spec;
    spec.name = std::move(name);
    spec.type = ParamTraits<T>::type;
    spec.doc = std::move(doc);
    params_.push_back(std::move(spec));
    return params_.back();
  }

  // What the node does when process() throws, unless the graph says otherwise.
  Contract& default_on_error(OnError policy) {
    on_error_ = policy;
    return *this;
  }

  // Marks the node type as a cross-process bridge (see BridgeRole).
  Contract& bridge(BridgeRole role, std::string transport) {
    bridge_role_ = role;
    bridge_transport_ = std::move(transport);
    return *this;
  }
  BridgeRole bridge_role() const { return bridge_role_; }

  // For sources whose process() waits for data from outside the graph (a topic, a device, a
  // socket): with the default thread count the scheduler adds a worker for each such source in a
  // graph, so that waiting sources never hold every worker while the rest of the graph has work.
  Contract& waits_for_data() {
    waits_for_data_ = true;
    return *this;
  }
  bool waits() const { return waits_for_data_; }
  const std::string& bridge_transport() const { return bridge_transport_; }

  const std::string& doc() const { return doc_; }
  const std::vector<PortSpec>& inputs() const { return inputs_; }
  const std::vector<PortSpec>& outputs() const { return outputs_; }
  const std::vector<ParamSpec>& params() const { return params_; }
  OnError on_error() const { return on_error_; }

  const PortSpec* find_input(const std::string& name) const { return find(inputs_, name); }
  const PortSpec* find_output(const std::string& name) const { return find(outputs_, name); }
  const ParamSpec* find_param(const std::string& name) const {
    auto it = std::find_if(params_.begin(), params_.end(), [&](const ParamSpec& p) { return p.name == name; });
    return it == params_.end() ? nullptr : &*it;
  }

 private:
  static const PortSpec* find(const std::vector<PortSpec>& ports, const std::string& name) {
    auto it = std::find_if(ports.begin(), ports.end(), [&](const PortSpec& p) { return p.name == name; });
    return it == ports.end() ? nullptr : &*it;
  }
  template <class T>
  static auto to_stored(const T& v) {
    if constexpr (std::is_same_v<T, const char*> || std::is_array_v<T>) return std::string(v);
    else return v;
  }

  std::string doc_;
  std::vector<PortSpec> inputs_, outputs_;
  std::vector<ParamSpec> params_;
  OnError on_error_ = OnError::Stop;
  TypeId provides_;
  BridgeRole bridge_role_ = BridgeRole::None;
  bool waits_for_data_ = false;
  std::string bridge_transport_;
};

}  // namespace graspflow
