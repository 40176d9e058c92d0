// Graphs across processes: `process:` labels, the part `--process NAME` loads (bridges in place
// of crossing edges, only the resources it needs) and the errors for edges that cannot travel.
#include "loader_support.hpp"

namespace graspflow::test {
namespace {

// cam (process camera) -> twice (main) -> sink (arm); store is named by twice only.
const char* kSplit =
    "graph: split\n"
    "resources: {store: {type: store}, other: {type: other}}\n"
    "nodes:\n"
    "  cam:   {type: counter, process: camera, params: {count: 3}}\n"
    "  twice: {type: store_user, params: {store: store}}\n"
    "  sink:  {type: record, process: arm}\n"
    "  tap:   {type: record, process: arm}\n"
    "edges:\n"
    "  - {from: cam.value, to: twice.in, queue: 2, policy: latest}\n"
    "  - cam.value -> sink.in\n"
    "  - cam.value -> tap.in\n";

LoadedGraph load_part(const std::string& yaml, const std::string& process) {
  LoadOptions options;
  options.process = process;
  options.transport = "test";
  return load_graph_text(yaml, "test.yaml", test_registry(), options, graphs_dir());
}

std::vector<std::string> names(const GraphModel& g) {
  std::vector<std::string> out;
  for (const auto& n : g.nodes) out.push_back(n.name + ":" + n.type);
  return out;
}

TEST(Processes, WholeGraphIgnoresTheLabels) {
  const auto g = load_text(kSplit);
  ASSERT_TRUE(g.ok()) << all_diagnostics(g);
  EXPECT_EQ(g.model->nodes.size(), 4u);
  EXPECT_EQ(node_named(*g.model, "cam").process, "camera");
  EXPECT_EQ(node_named(*g.model, "twice").process, "");
}

TEST(Processes, ProducerSideGetsOneSenderPerPort) {
  const auto g = load_part(kSplit, "camera");
  ASSERT_TRUE(g.ok()) << all_diagnostics(g);
  EXPECT_EQ(names(*g.model), (std::vector<std::string>{"cam:counter", "send:cam.value:test_send_int"}));
  ASSERT_EQ(g.model->edges.size(), 1u);
  EXPECT_EQ(g.model->edges[0].text, "cam.value -> /graspflow/split/cam/value");
  const auto& send = node_named(*g.model, "send:cam.value");
  EXPECT_EQ(send.params.get<std::string>("topic"), "/graspflow/split/cam/value");
  // The camera part needs no resource.
  EXPECT_TRUE(g.model->resources.empty());
}

TEST(Processes, ConsumerSideGetsOneReceiverPerEdgeWithItsQueue) {
  const auto main = load_part(kSplit, "main");
  ASSERT_TRUE(main.ok()) << all_diagnostics(main);
  EXPECT_EQ(names(*main.model), (std::vector<std::string>{"twice:store_user", "receive:twice.in:test_receive_int"}));
  const auto& recv = node_named(*main.model, "receive:twice.in");
  EXPECT_EQ(recv.params.get<std::string>("topic"), "/graspflow/split/cam/value");
  EXPECT_EQ(recv.params.get<std::int64_t>("queue"), 2);
  EXPECT_EQ(recv.params.get<std::string>("policy"), "latest");
  ASSERT_EQ(main.model->edges.size(), 1u);
  EXPECT_EQ(main.model->edges[0].policy, QueuePolicy::Latest);
  EXPECT_EQ(main.model->edges[0].capacity, 2u);
  // Only the resource its node names, re-indexed.
  ASSERT_EQ(main.model->resources.size(), 1u);
  EXPECT_EQ(main.model->resources[0].name, "store");
  EXPECT_EQ(node_named(*main.model, "twice").resource_refs.at("store"), 0);
  // The receiver is a source and comes first.
  EXPECT_EQ(main.model->nodes[static_cast<std::size_t>(main.model->topo_order.front())].name, "receive:twice.in");

  const auto arm = load_part(kSplit, "arm");
  ASSERT_TRUE(arm.ok()) << all_diagnostics(arm);
  EXPECT_EQ(names(*arm.model), (std::vector<std::string>{"sink:record", "tap:record", "receive:sink.in:test_receive_int",
                                                         "receive:tap.in:test_receive_int"}));
  EXPECT_EQ(node_named(*arm.model, "receive:sink.in").params.get<std::string>("policy"), "block");
}

TEST(Processes, UnknownProcessListsTheGraphsProcesses) {
  const auto g = load_part(kSplit, "gpu");
  ASSERT_FALSE(g.ok());
  ASSERT_EQ(g.diagnostics.size(), 1u);
  EXPECT_EQ(g.diagnostics[0].message,
            "--process 'gpu': graph 'split' has no node in that process (processes: arm, camera, main)");
}

TEST(Processes, CrossingEdgesThatCannotTravelAreErrorsAtTheEdge) {
  // An int64 travels; an image does not (the "test" transport has no bridge for it).
  const auto g = load_part(
      "nodes:\n"
      "  src:  {type: image_source, process: a}\n"
      "  sink: {type: image_sink}\n"
      "  n:    {type: counter, process: a}\n"
      "  acc:  {type: accumulate}\n"
      "edges:\n"
      "  - src.image -> sink.image\n"
      "  - n.value -> acc.in\n"
      "  - {from: acc.out, to: acc.previous, back_edge: true}\n",
      "a");
  std::vector<std::string> got;
  for (const auto& d : g.diagnostics) got.push_back(d.str());
  ASSERT_EQ(got.size(), 1u) << all_diagnostics(g);
  EXPECT_EQ(got[0].rfind("test.yaml:7:5: error: edge 'src.image -> sink.image' crosses from process 'a' to 'main', but no "
                         "'test' bridge carries graspflow::Image (types that travel: long",
                         0),
            0u)
      << all_diagnostics(g);
}

TEST(Processes, WithoutTheTransportAWholeGraphCheckOnlyWarns) {
  // A build without the ros plugin: the labelled graph still loads and runs whole.
  LoadOptions options;
  options.check_processes = true;
  options.transport = "carrier-pigeon";
  const auto g = load_graph_text(kSplit, "test.yaml", test_registry(), options, graphs_dir());
  ASSERT_TRUE(g.ok()) << all_diagnostics(g);
  ASSERT_EQ(g.diagnostics.size(), 1u) << all_diagnostics(g);
  EXPECT_EQ(g.diagnostics[0].severity, Diagnostic::Severity::Warning);
  EXPECT_NE(g.diagnostics[0].message.find("no plugin provides 'carrier-pigeon' bridges"), std::string::npos);
  // Running a part needs it.
  options.process = "camera";
  EXPECT_FALSE(load_graph_text(kSplit, "test.yaml", test_registry(), options, graphs_dir()).ok());
}

TEST(Processes, BadProcessLabel) {
  const auto g = load_text("nodes: {src: {type: counter, process: 'a b'}, sink: {type: record}}\nedges: [src.value -> sink.in]\n");
  ASSERT_EQ(g.diagnostics.size(), 1u) << all_diagnostics(g);
  EXPECT_EQ(g.diagnostics[0].str(),
            "test.yaml:1:40: error: node 'src': 'process' must be a process name (no spaces, '/', ':' or '.'), got \"a b\"");
}

}  // namespace
}  // namespace graspflow::test
