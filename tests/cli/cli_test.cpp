// The `graspflow` command line: verbs, exit codes, reports, SIGINT.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "graspflow/plugin.hpp"

namespace {

struct Result {
  int code = -1;
  std::string out, err;
};

// Per test: ctest runs the test cases as parallel processes, which must not share files.
std::string tmp(const std::string& name) {
  return ::testing::TempDir() + "cli_" + ::testing::UnitTest::GetInstance()->current_test_info()->name() + "_" + name;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string write(const std::string& name, const std::string& text) {
  const std::string path = tmp(name);
  std::ofstream(path) << text;
  return path;
}

// Runs the CLI with the test plugins on the plugin path; stdout and stderr captured apart.
Result cli(const std::string& args, bool with_test_plugins = true) {
  const std::string out = tmp("stdout.txt"), err = tmp("stderr.txt");
  const std::string cmd = std::string(GRASPFLOW_CLI) + (with_test_plugins ? " --plugin-path " GRASPFLOW_TEST_PLUGIN_DIR : "") +
                          " " + args + " >" + out + " 2>" + err;
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
}

const char* kChain = R"(graph: cli_chain
nodes:
  src: {type: counter, params: {count: 20}}
  f: {type: affine, params: {factor: 2}}
  rec: {type: record}
edges: [src.value -> f.in, f.out -> rec.in]
)";

TEST(Cli, EveryVerbHasHelp) {
  for (const char* verb : {"run", "validate", "plugins", "dot", "bench"}) {
    const Result r = cli(std::string(verb) + " --help");
    EXPECT_EQ(r.code, 0) << verb;
    EXPECT_NE(r.out.find("Usage:"), std::string::npos) << verb << ": " << r.out;
  }
  const Result r = cli("--help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("Exit codes"), std::string::npos);
}

TEST(Cli, UnknownVerbOrOptionIsAUsageError) {
  const Result verb = cli("valdate x.yaml");
  EXPECT_EQ(verb.code, 2);
  EXPECT_NE(verb.err.find("unknown verb 'valdate' (did you mean 'validate'?)"), std::string::npos) << verb.err;
  EXPECT_EQ(cli("frobnicate").code, 2);
  EXPECT_EQ(cli("run --frames").code, 2);
  EXPECT_EQ(cli("run x.yaml --threads 0").code, 2);
}

TEST(Cli, PluginPathMayFollowTheVerb) {
  const std::string good = write("good_after.yaml", kChain);
  const Result r = cli("validate " + good + " --plugin-path " GRASPFLOW_TEST_PLUGIN_DIR, false);
  EXPECT_EQ(r.code, 0) << r.err;
}

TEST(Cli, ValidateExitCodes) {
  const std::string good = write("good.yaml", kChain);
  const std::string bad = write("bad.yaml", "graph: bad\nnodes:\n  src: {type: countr}\nedges: []\n");
  Result r = cli("validate " + good);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("ok (3 nodes, 2 edges)"), std::string::npos) << r.out;
  r = cli("validate " + good + " " + bad);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find(bad + ":3:15: error: node 'src': unknown node type 'countr' (did you mean 'counter'?)"),
            std::string::npos)
      << r.err;
  r = cli("validate " + tmp("missing.yaml"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find(tmp("missing.yaml") + ": error: cannot read graph file"), std::string::npos) << r.err;
}

TEST(Cli, RunWritesTheReportWithOverridesApplied) {
  const std::string graph = write("chain.yaml", kChain), report = tmp("report.json");
  const Result r = cli("run " + graph + " --set f.factor=3 --threads 2 --report " + report + " --stats");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("graph cli_chain: 20 frames"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(slurp(report));
  EXPECT_EQ(j["graph"], "cli_chain");
  EXPECT_EQ(j["frames"], 20);
  EXPECT_GT(j["wall_s"].get<double>(), 0);
  for (const char* node : {"src", "f", "rec"})
    for (const char* key : {"count", "mean_ms", "p50_ms", "p99_ms", "max_ms", "errors"})
      EXPECT_TRUE(j["nodes"][node].contains(key)) << node << "." << key;
  EXPECT_EQ(j["edges"]["f.out -> rec.in"]["dropped"], 0);
  EXPECT_EQ(j["metrics"]["value"]["max"], 19 * 3) << "--set f.factor=3 took effect";
  for (const char* key : {"count", "mean", "min", "max"}) EXPECT_TRUE(j["metrics"]["value"].contains(key));
}

TEST(Cli, BadOverrideIsAnInvalidGraph) {
  const std::string graph = write("chain2.yaml", kChain);
  const Result r = cli("run " + graph + " --set f.factr=3");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("<command line>: error: --set 'f.factr=3': node 'f': unknown parameter 'factr' for type "
                       "'affine' (did you mean 'factor'?)"),
            std::string::npos)
      << r.err;
}

TEST(Cli, ANodeFailureExitsWith3AndNamesTheNode) {
  const std::string graph = write("fail.yaml", R"(graph: cli_fail
nodes:
  src: {type: counter}
  f: {type: fail, params: {fail_on: [2]}}
  rec: {type: record}
edges: [src.value -> f.in, f.out -> rec.in]
)");
  const Result r = cli("run " + graph);
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find(": graph 'cli_fail': node 'f' (type 'fail') failed at timestamp 2000000"), std::string::npos) << r.err;
}

TEST(Cli, PluginsJsonListsEveryNodeWithPortsAndParams) {
  const Result r = cli("plugins --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j.is_array());
  std::map<std::string, nlohmann::json> by_type;
  for (const auto& t : j) by_type[t["type"]] = t;
  ASSERT_TRUE(by_type.count("counter")) << r.out;
  ASSERT_TRUE(by_type.count("gaussian_blur")) << "built-in plugins are listed too";
  const auto& counter = by_type["counter"];
  EXPECT_EQ(counter["outputs"][0]["name"], "value");
  EXPECT_EQ(counter["outputs"][0]["type"], "long");
  bool found = false;
  for (const auto& p : counter["params"])
    if (p["name"] == "count") {
      found = true;
      EXPECT_EQ(p["type"], "int");
      EXPECT_EQ(p["default"], "10");
      EXPECT_FALSE(p["doc"].get<std::string>().empty());
    }
  EXPECT_TRUE(found);
  for (const auto& t : j) {
    if (t["kind"] == "resource") {
      EXPECT_TRUE(t.contains("provides") && t.contains("params")) << t["type"];
    } else {
      EXPECT_EQ(t["kind"], "node") << t["type"];
      EXPECT_TRUE(t.contains("inputs") && t.contains("outputs") && t.contains("params")) << t["type"];
    }
    EXPECT_FALSE(t["library"].get<std::string>().empty()) << t["type"];
  }
  // Resource types with what they provide, and resource parameters with the type they name.
  ASSERT_TRUE(by_type.count("store")) << r.out;
  EXPECT_EQ(by_type["store"]["kind"], "resource");
  EXPECT_EQ(by_type["store"]["provides"], "test_resources::Store");
  ASSERT_TRUE(by_type.count("store_user"));
  EXPECT_EQ(by_type["store_user"]["params"][0]["resource"], "test_resources::Store");
  ASSERT_TRUE(by_type.count("sim_world")) << "the sim plugin's resources are listed";
}

TEST(Cli, ABrokenPluginIsAnErrorNamingTheFile) {
  const Result r = cli("--plugin-path " GRASPFLOW_BROKEN_PLUGIN_DIR "/abi plugins", false);
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("libgraspflow_bad_abi.so: plugin ABI version 999, but this graspflow expects ABI version " +
                       std::to_string(GRASPFLOW_ABI_VERSION)),
            std::string::npos)
      << r.err;
}

TEST(Cli, DotOutputRendersWithGraphviz) {
  const std::string graph = write("dot.yaml", kChain), dot = tmp("g.dot"), png = tmp("g.png");
  const Result r = cli("dot " + graph + " -o " + dot);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(slurp(dot).find("\"src\":\"o_value\" -> \"f\":\"i_in\""), std::string::npos) << slurp(dot);
  ASSERT_EQ(std::system(("dot -Tpng " + dot + " -o " + png).c_str()), 0) << "graphviz rejected the output";
  const std::string bytes = slurp(png);
  ASSERT_GT(bytes.size(), 8u);
  EXPECT_EQ(bytes.substr(1, 3), "PNG");
}

TEST(Cli, BenchPrintsASpeedupTable) {
  const std::string graph = write("bench.yaml", kChain);
  const Result r = cli("bench " + graph + " --frames 50 --threads 1,2 --repeat 1");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("speedup"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("1.00x"), std::string::npos) << r.out;
}

TEST(Cli, UnknownVerbsRunTheMatchingExecutableNextToTheCli) {
  const std::string cli_path = GRASPFLOW_CLI;
  const std::string verb_exe = cli_path.substr(0, cli_path.rfind('/')) + "/graspflow-cli-test-verb";
  std::ofstream(verb_exe) << "#!/bin/sh\necho \"verb got: $*\"\n";
  ASSERT_EQ(std::system(("chmod +x " + verb_exe).c_str()), 0);
  const Result r = cli("cli-test-verb one two", false);
  std::remove(verb_exe.c_str());
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "verb got: one two\n");
  EXPECT_EQ(cli("cli-test-verb one", false).code, 2) << "gone again: a usage error";
}

TEST(Cli, SigintDrainsStopsEveryNodeAndExits130) {
  const std::string stop_file = tmp("sigint_stop.txt"), first_file = tmp("sigint_first.txt"), report = tmp("sigint.json");
  std::remove(stop_file.c_str());
  std::remove(first_file.c_str());
  const std::string graph = write("live.yaml", R"(graph: live
nodes:
  src: {type: counter, params: {count: -1, period_ms: 2}}
  rec: {type: record, params: {stop_file: )" + stop_file + ", first_file: " + first_file + R"(}}
edges: [src.value -> rec.in]
)");
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    freopen("/dev/null", "w", stdout);
    execl(GRASPFLOW_CLI, GRASPFLOW_CLI, "--plugin-path", GRASPFLOW_TEST_PLUGIN_DIR, "run", graph.c_str(), "--report",
          report.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // SIGINT once frames flow (a sanitizer build under load takes seconds to load the plugins), then
  // a few more frames.
  for (int i = 0; i < 600 && !std::ifstream(first_file); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  const auto j = nlohmann::json::parse(slurp(report));
  EXPECT_GT(j["frames"].get<int>(), 0);
  std::ifstream in(stop_file);
  int seen = -1;
  in >> seen;
  EXPECT_EQ(seen, j["frames"].get<int>()) << "the sink's stop() ran after every produced frame was drained";
}

}  // namespace
