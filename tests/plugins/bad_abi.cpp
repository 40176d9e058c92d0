// A plugin built against a different ABI version: the loader must refuse it.
#undef GRASPFLOW_ABI_VERSION
#include "graspflow/plugin.hpp"
#undef GRASPFLOW_ABI_VERSION
#define GRASPFLOW_ABI_VERSION 999

namespace {
class Nothing : public graspflow::Node {
 public:
  static graspflow::Contract describe() { return graspflow::Contract("never loaded"); }
  void process(graspflow::NodeContext&) override {}
};
}  // namespace

GRASPFLOW_PLUGIN("bad_abi", "0.0.1", GRASPFLOW_NODE(Nothing, "never_loaded"))
