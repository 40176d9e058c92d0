// libFuzzer target for the graph loader: the input bytes are a graph file. Whatever they are,
// load_graph_text() must answer with diagnostics or a consistent model — never crash, hang,
// leak, throw, or report an "internal error" (an exception that escaped the loader's checks).
//
// Built with GRASPFLOW_FUZZ=ON and clang; tools/run-fuzz.sh builds it and runs it seeded with
// the graphs under tests/graphs.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "graspflow/runtime.hpp"

namespace {

// Through the real plugin loader, once: what the fuzzer exercises is the graph loader.
const graspflow::PluginRegistry& registry() {
  static graspflow::PluginRegistry r;
  static const bool loaded = [] {
    std::vector<std::string> errors;
    r.load_directories({GRASPFLOW_TEST_PLUGIN_DIR}, errors);
    for (const auto& e : errors) std::fprintf(stderr, "graph_loader_fuzz: %s\n", e.c_str());
    return errors.empty() && r.find("counter") != nullptr;
  }();
  if (!loaded) {
    std::fprintf(stderr, "graph_loader_fuzz: cannot load the test plugins from %s\n", GRASPFLOW_TEST_PLUGIN_DIR);
    std::abort();
  }
  return r;
}

[[noreturn]] void fail(const std::string& why) {
  std::fprintf(stderr, "graph_loader_fuzz: %s\n", why.c_str());
  std::abort();
}

// A model the loader accepted must be one the scheduler can index without checks.
void check_model(const graspflow::GraphModel& m) {
  const int n = static_cast<int>(m.nodes.size());
  if (m.nodes.empty()) fail("an accepted graph without nodes");
  if (static_cast<int>(m.topo_order.size()) != n) fail("topo_order does not list every node");
  for (const auto& node : m.nodes)
    if (!node.entry) fail("accepted node '" + node.name + "' has no type");
  for (const auto& e : m.edges) {
    if (e.from < 0 || e.from >= n || e.to < 0 || e.to >= n) fail("edge '" + e.text + "' names a node out of range");
    if (e.from_port < 0 || e.from_port >= static_cast<int>(m.nodes[e.from].contract().outputs().size()) ||
        e.to_port < 0 || e.to_port >= static_cast<int>(m.nodes[e.to].contract().inputs().size()))
      fail("edge '" + e.text + "' names a port out of range");
    if (e.capacity < 1) fail("edge '" + e.text + "' has an empty queue");
  }
  if (m.max_in_flight < 1) fail("max_in_flight < 1");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  // Overrides go through the same checks; a fixed set is enough to reach that code.
  graspflow::LoadOptions options;
  options.overrides = {"src.count=3", "c.labels=[a, b]"};
  const auto g = graspflow::load_graph_text(text, "fuzz.yaml", registry(), options, GRASPFLOW_FUZZ_BASE_DIR);
  bool error = false;
  for (const auto& d : g.diagnostics) {
    if (d.message.rfind("internal error", 0) == 0) fail(d.str());
    error |= d.severity == graspflow::Diagnostic::Severity::Error;
    if (d.str().empty()) fail("empty diagnostic");
  }
  if (g.ok() == error) fail(std::string("ok() is ") + (g.ok() ? "true" : "false") + " but errors were " +
                            (error ? "" : "not ") + "reported");
  if (g.ok()) {
    check_model(*g.model);
    if (graspflow::to_dot(*g.model).empty()) fail("empty dot output");
  }
  return 0;
}
