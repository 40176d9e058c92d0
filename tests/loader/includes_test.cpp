// Includes: a fragment's nodes, edges and frames join the graph; nested includes work; what a
// fragment may not contain is an error in the fragment's file.
#include <filesystem>
#include <fstream>

#include "loader_support.hpp"

namespace graspflow::test {
namespace {

TEST(Includes, MergeNodesEdgesAndFrames) {
  const std::string path = graphs_dir() + "/valid/cell_with_include.yaml";
  const auto g = load_graph_file(path, test_registry());
  ASSERT_TRUE(g.ok()) << all_diagnostics(g);
  EXPECT_TRUE(g.diagnostics.empty()) << all_diagnostics(g);
  const GraphModel& m = *g.model;
  EXPECT_EQ(m.name, "cell_with_include");
  EXPECT_EQ(m.description, "the loader merges nodes, edges and frames of included fragments");
  // The fragment's nodes come first (they are read before the including file's own).
  std::vector<std::string> names;
  for (const auto& n : m.nodes) names.push_back(n.name);
  EXPECT_EQ(names, (std::vector<std::string>{"camera", "filter", "scale", "sink"}));
  EXPECT_EQ(node_named(m, "camera").params.get<int>("count"), 4);
  EXPECT_EQ(node_named(m, "filter").params.get<int>("offset"), 10);
  ASSERT_EQ(m.edges.size(), 3u);
  EXPECT_EQ(m.edges[0].text, "camera.value -> filter.in");
  EXPECT_EQ(m.edges[0].loc.file, graphs_dir() + "/fragments/ur5_table.yaml");
  EXPECT_EQ(m.edges[0].loc.line, 8);
  EXPECT_EQ(m.edges[1].text, "filter.out -> scale.in");
  // Frames from all three files: the root's, the fragment's and the nested fragment's.
  for (const char* f : {"world", "base_link", "camera", "table", "cube"}) EXPECT_TRUE(m.frames.has(f)) << f;
  EXPECT_TRUE(m.frames.lookup("world", "camera").translation().isApprox(Eigen::Vector3d(0.4, 0, 1)));
  EXPECT_TRUE(m.frames.lookup("world", "cube").translation().isApprox(Eigen::Vector3d(1, 0.5, 0.8)));
}

TEST(Includes, NodesRememberTheDirectoryOfTheirFile) {
  const auto g = load_graph_file(graphs_dir() + "/valid/cell_with_include.yaml", test_registry());
  ASSERT_TRUE(g.ok()) << all_diagnostics(g);
  EXPECT_EQ(node_named(*g.model, "camera").base_dir, graphs_dir() + "/fragments");
  EXPECT_EQ(node_named(*g.model, "sink").base_dir, graphs_dir() + "/valid");
}

TEST(Includes, ResolveAgainstTheBaseDirOfText) {
  const auto g = load_text(
      "include: fragments/ur5_table.yaml\n"
      "nodes: {sink: {type: record}}\n"
      "edges: [filter.out -> sink.in]\n",
      {}, graphs_dir());
  ASSERT_TRUE(g.ok()) << all_diagnostics(g);
  EXPECT_EQ(g.model->nodes.size(), 3u);
}

TEST(Includes, FragmentsMayNotNameTheGraph) {
  // Written to a temporary directory: the fragment's own error must name the fragment's file.
  const std::string dir = (std::filesystem::path(::testing::TempDir()) / "graspflow_includes").string();
  std::filesystem::create_directories(dir);
  {
    std::ofstream(dir + "/frag.yaml") << "graph: other\nmax_in_flight: 3\nnodes: {src: {type: counter}}\n";
    std::ofstream(dir + "/root.yaml") << "include: frag.yaml\nnodes: {sink: {type: record}}\nedges: [src.value -> sink.in]\n";
  }
  const auto g = load_graph_file(dir + "/root.yaml", test_registry());
  ASSERT_FALSE(g.ok());
  ASSERT_EQ(g.diagnostics.size(), 2u) << all_diagnostics(g);
  EXPECT_EQ(g.diagnostics[0].str(),
            dir + "/frag.yaml:1:1: error: 'graph' belongs in the top-level graph file, not in an included fragment");
  EXPECT_EQ(g.diagnostics[1].str(),
            dir + "/frag.yaml:2:1: error: 'max_in_flight' belongs in the top-level graph file, not in an included fragment");
}

TEST(Includes, AnEmptyFragmentIsOnlyAWarning) {
  const std::string dir = (std::filesystem::path(::testing::TempDir()) / "graspflow_includes_empty").string();
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/empty.yaml") << "# nothing here yet\n";
  const auto g = load_text("include: empty.yaml\nnodes: {src: {type: counter}, sink: {type: record}}\n"
                           "edges: [src.value -> sink.in]\n",
                           {}, dir);
  EXPECT_TRUE(g.ok()) << all_diagnostics(g);
  ASSERT_EQ(g.diagnostics.size(), 1u);
  EXPECT_EQ(g.diagnostics[0].str(), dir + "/empty.yaml: warning: the included file is empty");
}

TEST(ValidGraphs, AllLoadWithoutDiagnostics) {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(graphs_dir() + "/valid")) {
    if (entry.path().extension() != ".yaml") continue;
    ++count;
    const auto g = load_graph_file(entry.path().string(), test_registry());
    EXPECT_TRUE(g.ok() && g.diagnostics.empty()) << entry.path() << "\n" << all_diagnostics(g);
  }
  EXPECT_GE(count, 3);
}

}  // namespace
}  // namespace graspflow::test
