// Registers a node type that test_nodes already registers ("counter"): the loader must name both files.
#include "graspflow/plugin.hpp"

namespace {
class Counter : public graspflow::Node {
 public:
  static graspflow::Contract describe() { return graspflow::Contract("a second counter"); }
  void process(graspflow::NodeContext& ctx) override { ctx.close(); }
};
}  // namespace

GRASPFLOW_PLUGIN("duplicate", "0.0.1", GRASPFLOW_NODE(Counter, "counter"))
