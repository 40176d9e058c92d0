// hello: the smallest useful graspflow plugin, built out of tree against the installed SDK.
//
// Three node types, one per role a node can play:
//   hello_ramp          source   emits start, start+step, ... `count` times, then closes
//   hello_scale_offset  process  out = in * gain + offset
//   hello_record        sink     records every value it receives as a named metric
//
// Example graph (hello.yaml next to this folder's CMakeLists.txt):
//
//   graph: hello
//   nodes:
//     ramp:   {type: hello_ramp, params: {count: 5, start: 1.0, step: 0.5}}
//     scale:  {type: hello_scale_offset, params: {gain: 2.0, offset: 1.0}}
//     record: {type: hello_record, params: {metric: hello_value}}
//   edges:
//     - ramp.value -> scale.in
//     - scale.out -> record.in
//
// The type names carry the plugin's name because node types share one namespace across every
// plugin the loader finds, and a type registered twice stops the run.
#include <cstdint>
#include <string>

#include "graspflow/plugin.hpp"

namespace gf = graspflow;

namespace {

// Source: a node without inputs. The scheduler keeps calling process() until the node closes
// (or --frames N is reached), each call producing one frame.
class Ramp : public gf::Node {
 public:
  static gf::Contract describe() {
    gf::Contract c("Emits start + i * step for i = 0 .. count-1, then closes");
    c.output<double>("value", "the ramp value of this frame");
    c.param<std::int64_t>("count", 10, "values to emit before closing").at_least(0);
    c.param<double>("start", 0.0, "first value");
    c.param<double>("step", 1.0, "increment per frame");
    c.param<double>("period_ms", 33.0, "time between two frames' timestamps (not a sleep)").at_least(0.001);
    return c;
  }

  void process(gf::NodeContext& ctx) override {
    const auto& p = ctx.params();
    const std::int64_t i = ctx.invocation();
    if (i >= p.get<std::int64_t>("count")) return ctx.close();
    // A real sensor would stamp its acquisition time; a synthetic one spaces frames evenly.
    ctx.set_timestamp(static_cast<gf::Timestamp>(static_cast<double>(i) * p.get<double>("period_ms") * 1e6));
    ctx.emit<double>("value", p.get<double>("start") + static_cast<double>(i) * p.get<double>("step"));
  }
};

// Processing node: one input, one output, parameters read through the validated Params.
class ScaleOffset : public gf::Node {
 public:
  static gf::Contract describe() {
    gf::Contract c("Affine map of a number: out = in * gain + offset");
    c.input<double>("in", "value to transform");
    c.output<double>("out", "in * gain + offset");
    c.param<double>("gain", 1.0, "multiplier");
    c.param<double>("offset", 0.0, "added after scaling");
    return c;
  }

  // Parameters cannot change during a run, so they are read once.
  void start(gf::NodeContext& ctx) override {
    gain_ = ctx.params().get<double>("gain");
    offset_ = ctx.params().get<double>("offset");
  }

  void process(gf::NodeContext& ctx) override { ctx.emit("out", ctx.in<double>("in") * gain_ + offset_); }

 private:
  double gain_ = 1.0, offset_ = 0.0;
};

// Sink: a node without outputs. Named metrics end up in the run report (count, mean, min, max,
// sum), which is how a graph's result is checked without a custom output format.
class Record : public gf::Node {
 public:
  static gf::Contract describe() {
    gf::Contract c("Records each value as a named metric of the run report");
    c.input<double>("in", "value to record");
    c.param<std::string>("metric", "value", "metric name in the run report");
    return c;
  }

  void process(gf::NodeContext& ctx) override {
    ctx.record(ctx.params().get<std::string>("metric"), ctx.in<double>("in"));
  }
};

}  // namespace

GRASPFLOW_PLUGIN("hello", "1.0.0",
                 GRASPFLOW_NODE(Ramp, "hello_ramp"),
                 GRASPFLOW_NODE(ScaleOffset, "hello_scale_offset"),
                 GRASPFLOW_NODE(Record, "hello_record"))
