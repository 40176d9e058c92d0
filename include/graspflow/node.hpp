// Node: the unit of work in a graph. The framework calls start() once, process() once per
// timestamp (in timestamp order, never concurrently for one instance) and stop() once for every
// started node, even after an error elsewhere. State shared between nodes (a simulated world, an
// arm) is a resource (resource.hpp), not a global.
//
// A minimal node:
//
//   class Scale : public graspflow::Node {
//    public:
//     static graspflow::Contract describe() {
//       graspflow::Contract c("Multiplies a number by a factor");
//       c.input<double>("in", "value");
//       c.output<double>("out", "value * factor");
//       c.param<double>("factor", 2.0, "multiplier");
//       return c;
//     }
//     void process(graspflow::NodeContext& ctx) override {
//       ctx.emit("out", ctx.in<double>("in") * ctx.params().get<double>("factor"));
//     }
//   };
//   GRASPFLOW_PLUGIN("example", "1.0.0", GRASPFLOW_NODE(Scale, "scale"))
#pragma once

#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

#include "graspflow/contract.hpp"
#include "graspflow/frames.hpp"
#include "graspflow/packet.hpp"
#include "graspflow/params.hpp"
#include "graspflow/resource.hpp"

namespace graspflow {

// What a node sees of the running graph. Implemented by the scheduler (and the test harness).
// Resources named by the node's parameters: ctx.resource<T>("param") (see resource.hpp).
class NodeContext : public ResourceAccess {
 public:
  virtual const std::string& node_name() const = 0;
  virtual const std::string& graph_name() const = 0;
  virtual const Params& params() const = 0;
  virtual const FrameTree& frames() const = 0;
  // A path resolved against the directory of the graph file that declared this node (absolute
  // paths are returned unchanged). Parameters declared .file() or .directory() arrive resolved.
  virtual std::string resolve_path(const std::string& path) const = 0;

  // Timestamp of the current invocation; outputs are stamped with it.
  virtual Timestamp timestamp() const = 0;
  // Sources only: set the acquisition time of the frame being produced (before emitting).
  // The default for a source is its frame index.
  virtual void set_timestamp(Timestamp ts) = 0;
  // How many times process() has been called on this node before the current call.
  virtual std::int64_t invocation() const = 0;

  // The packet on an input port at this timestamp; empty when the port has no value now.
  virtual const Packet& input(std::string_view port) const = 0;
  bool has(std::string_view port) const { return !input(port).empty(); }
  // The payload on an input port; throws naming the node and port when it is empty.
  template <class T>
  const T& in(std::string_view port) const {
    const Packet& p = input(port);
    if (p.empty())
      throw std::runtime_error("node '" + node_name() + "': input '" + std::string(port) + "' has no value");
    return p.get<T>();
  }

  // Sends a packet on an output port (at most once per port per invocation). The packet's type
  // must match the port's declared type; it is re-stamped with timestamp().
  virtual void emit(std::string_view port, Packet packet) = 0;
  template <class T>
  void emit(std::string_view port, T value) {
    emit(port, Packet::make<T>(std::move(value), timestamp()));
  }

  // Sources only: no more data; the graph drains and stops once every source has closed.
  virtual void close() = 0;
  // True once the run is being stopped (SIGINT, frame limit, error elsewhere): long-running
  // nodes should return early.
  virtual bool stop_requested() const = 0;
  // From process(): ends the run the way sources running out do — no source produces another
  // frame, what is queued drains, every node stops normally (the run is not "interrupted"). For a
  // node that has what it came for, e.g. a calibration with all its views.
  virtual void end_run() = 0;

  // A named metric, aggregated over the run (count/mean/min/max) in the run report. Also allowed
  // in stop(), e.g. for an outcome decided when the run ends.
  virtual void record(std::string_view metric, double value) = 0;
  virtual void log(LogLevel level, std::string_view message) = 0;
};

class Node {
 public:
  virtual ~Node() = default;
  virtual void start(NodeContext& /*ctx*/) {}
  virtual void process(NodeContext& ctx) = 0;
  // Called once, between the last process() and stop(), when no input will bring another value
  // (every producer has finished and what it sent is consumed) while the rest of the graph may
  // still run. Not called when the run is stopped first. For a node that must tell the outside
  // its stream ended without waiting for the whole graph (a cross-process sender).
  virtual void inputs_ended(NodeContext& /*ctx*/) {}
  // Called once for every started node, also after errors: release hardware, make arms safe.
  virtual void stop(NodeContext& /*ctx*/) {}
};

}  // namespace graspflow
