// Unit tests of the hello nodes with the node test harness. NodeRunner builds a small graph
// around one node (a feeder per input, a collector per output) and runs it through the real
// loader and scheduler; here the node types come from the plugin library this project builds.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "graspflow/testing.hpp"

using graspflow::testing::NodeRunner;

namespace {

NodeRunner runner_for(const std::string& type) { return NodeRunner(type, {HELLO_PLUGIN_DIR}); }

TEST(HelloScaleOffset, AppliesGainThenOffsetAndKeepsTimestamps) {
  auto runner = runner_for("hello_scale_offset");
  runner.params("{gain: 3.0, offset: 0.5}").push<double>("in", 2.0, 10).push<double>("in", -1.0, 20);
  const auto result = runner.run();
  ASSERT_TRUE(result.ok) << result.error;
  const auto& out = runner.outputs("out");
  ASSERT_EQ(out.size(), 2u);
  EXPECT_DOUBLE_EQ(out[0].get<double>(), 6.5);
  EXPECT_EQ(out[0].timestamp(), 10);
  EXPECT_DOUBLE_EQ(out[1].get<double>(), -2.5);
  EXPECT_EQ(out[1].timestamp(), 20);
}

TEST(HelloScaleOffset, DefaultsAreTheIdentity) {
  auto runner = runner_for("hello_scale_offset");
  runner.push<double>("in", 4.25, 1);
  ASSERT_TRUE(runner.run().ok);
  ASSERT_EQ(runner.outputs("out").size(), 1u);
  EXPECT_DOUBLE_EQ(runner.outputs("out")[0].get<double>(), 4.25);
}

TEST(HelloScaleOffset, MisspelledParameterIsRejectedWithAHint) {
  auto runner = runner_for("hello_scale_offset");
  runner.params("{gian: 2.0}").push<double>("in", 1.0, 1);
  try {
    runner.run();
    FAIL() << "a misspelled parameter must not run";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean 'gain'"), std::string::npos) << e.what();
  }
}

TEST(HelloRamp, EmitsCountValuesThenCloses) {
  auto runner = runner_for("hello_ramp");
  runner.params("{count: 3, start: 1.0, step: 0.5, period_ms: 10}");
  const auto result = runner.run();
  ASSERT_TRUE(result.ok) << result.error;
  const auto& out = runner.outputs("value");
  ASSERT_EQ(out.size(), 3u);
  for (std::size_t i = 0; i < out.size(); ++i) {
    EXPECT_DOUBLE_EQ(out[i].get<double>(), 1.0 + 0.5 * static_cast<double>(i));
    EXPECT_EQ(out[i].timestamp(), static_cast<graspflow::Timestamp>(i) * 10'000'000);
  }
}

TEST(HelloRecord, RecordsEveryValueUnderTheMetricName) {
  auto runner = runner_for("hello_record");
  runner.params("{metric: seen}").push<double>("in", 3.0, 1).push<double>("in", 7.0, 2).push<double>("in", 5.0, 3);
  const auto result = runner.run();
  ASSERT_TRUE(result.ok) << result.error;
  ASSERT_EQ(result.report.metrics.count("seen"), 1u);
  const auto& m = result.report.metrics.at("seen");
  EXPECT_EQ(m.count, 3);
  EXPECT_DOUBLE_EQ(m.sum, 15.0);
  EXPECT_DOUBLE_EQ(m.mean, 5.0);
  EXPECT_DOUBLE_EQ(m.min, 3.0);
  EXPECT_DOUBLE_EQ(m.max, 7.0);
}

}  // namespace
