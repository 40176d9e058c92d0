// Did-you-mean suggestions, diagnostic formatting, and inputs that must not crash the loader.
#include <string>

#include "loader_support.hpp"

namespace graspflow::test {
namespace {

TEST(ClosestMatch, SuggestsTypos) {
  const std::vector<std::string> types = {"counter", "affine", "accumulate", "record"};
  EXPECT_EQ(closest_match("countr", types), "counter");
  EXPECT_EQ(closest_match("afine", types), "affine");
  EXPECT_EQ(closest_match("recrod", types), "record");  // a swap costs 2
  EXPECT_EQ(closest_match("counter", types), "counter");
}

TEST(ClosestMatch, StaysQuietWhenNothingIsClose) {
  EXPECT_EQ(closest_match("camera", {"counter", "affine"}), "");
  EXPECT_EQ(closest_match("x", {"y"}), "") << "replacing every letter is not a typo";
  EXPECT_EQ(closest_match("anything", {}), "");
}

TEST(ClosestMatch, AllowsMoreEditsInLongerWords) {
  // At most a third of the letters (and at least 2) may differ.
  EXPECT_EQ(closest_match("tolerance", {"tolerance_ms"}), "tolerance_ms");      // 3 of 9
  EXPECT_EQ(closest_match("tol", {"tolerance_ms"}), "");                        // 9 of 3
  EXPECT_EQ(closest_match("ab", {"abcd"}), "abcd");                             // 2, the minimum
  EXPECT_EQ(closest_match("frequency_hz", {"frequency", "freq"}), "frequency");  // the closer one
}

TEST(ClosestMatch, FirstOfEquallyCloseCandidatesWins) {
  EXPECT_EQ(closest_match("cat", {"bat", "car"}), "bat");
  EXPECT_EQ(closest_match("cat", {"car", "bat"}), "car");
}

TEST(DiagnosticText, HasFileLineColumnAndSeverity) {
  Diagnostic d{Diagnostic::Severity::Error, {"g.yaml", 3, 7}, "boom"};
  EXPECT_EQ(d.str(), "g.yaml:3:7: error: boom");
  d.severity = Diagnostic::Severity::Warning;
  d.loc.line = 0;
  EXPECT_EQ(d.str(), "g.yaml: warning: boom");
  d.loc.file.clear();
  EXPECT_EQ(d.str(), "graspflow: warning: boom");
}

TEST(Diagnostics, AreSortedByPosition) {
  const auto g = load_text(
      "nodes:\n"
      "  b: {type: nope}\n"
      "  a: {type: counter, params: {count: x}}\n"
      "edges: [a.value -> b.in]\n"
      "max_in_flight: 0\n");
  ASSERT_EQ(g.diagnostics.size(), 3u) << all_diagnostics(g);
  EXPECT_EQ(g.diagnostics[0].loc.line, 2);
  EXPECT_EQ(g.diagnostics[1].loc.line, 3);
  EXPECT_EQ(g.diagnostics[2].loc.line, 5);
}

TEST(Diagnostics, ColumnsSkipQuotes) {
  const auto g = load_text("nodes: {src: {type: counter}, sink: {type: record}}\nedges: [\"src.value -> sink.inn\"]\n");
  ASSERT_EQ(g.diagnostics.size(), 1u) << all_diagnostics(g);
  EXPECT_EQ(g.diagnostics[0].loc.line, 2);
  EXPECT_EQ(g.diagnostics[0].loc.col, 28) << "the column of 'inn' inside the quoted edge";
}

// Inputs found by fuzzing or typical of hand-written mistakes: each must give diagnostics, not
// an exception or a crash, and never an "internal error".
TEST(Robustness, OddInputsGiveDiagnostics) {
  const std::vector<std::string> inputs = {
      "",
      "\t",
      "---\n...\n",
      "nodes: &a {x: *a}\n",
      "nodes: {a: &b [*b]}\nedges: [*b]\n",
      "? [a, b]\n: c\n",
      "nodes: {? [x]: {type: counter}}\n",
      "nodes: {s: {type: counter, sync: {policy: [nearest]}}}\n",
      "nodes: {s: {type: sum, sync: {tolerance_ms: 3}}}\n",
      "nodes: {s: {type: sum, sync: nearest}}\n",
      "nodes: {s: {type: sum, sync: {policy: nearest, tolerance_ms: [1]}}}\n",
      "edges: [{to: a.b}, {from: x}, {}, [], ~, 5]\nnodes: {a: {type: record}}\n",
      "frames: [{parent: a}, {parent: a, child: b, file: {x: 1}}, {parent: a, child: b, file: f, key: [1]}]\n",
      "nodes: {c: {type: configurable, params: {labels: [[a]], offset: {x: 1}, model: {a: b}}}}\n",
      "include: [{a: b}, '', /]\n",
      "max_in_flight: 99999999999999999999999\nnodes: {a: {type: counter}}\n",
      std::string(5000, '[') + std::string(5000, ']'),
      std::string(3000, '{') ,
      "nodes:\n" + std::string(200, ' ') + "x: {type: counter}\n",
      // yaml-cpp 0.7's LoadAll loops forever on these (jbeder/yaml-cpp#1319); the fuzzer found it.
      "\n,\n",
      "nodes: {a: {type: counter}}\n---\n,\n",
      "- a: (b in (\n\"c\",\n    \"d\"\n    )  )  \n    ",
  };
  for (const auto& text : inputs) {
    const auto g = load_text(text, {"a.b=[", "x.y=1", "=", "a.=3"});
    EXPECT_FALSE(g.ok()) << text;
    EXPECT_FALSE(g.diagnostics.empty()) << text;
    for (const auto& d : g.diagnostics) EXPECT_EQ(d.message.find("internal error"), std::string::npos) << d.str();
  }
}

}  // namespace
}  // namespace graspflow::test
