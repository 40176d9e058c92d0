// The node test harness (graspflow/testing.hpp), on a node linked into the test and on a node
// from a plugin library.
#include <gtest/gtest.h>

#include "graspflow/testing.hpp"

namespace graspflow::test {
namespace {

class Scale : public Node {
 public:
  static Contract describe() {
    Contract c("multiplies by a factor");
    c.input<double>("in", "value");
    c.optional_input<double>("bias", "added when present");
    c.output<double>("out", "in * factor (+ bias)");
    c.param<double>("factor", 2.0, "multiplier");
    return c;
  }
  void process(NodeContext& ctx) override {
    double v = ctx.in<double>("in") * ctx.params().get<double>("factor");
    if (ctx.has("bias")) v += ctx.in<double>("bias");
    ctx.emit("out", v);
  }
};

TEST(NodeRunner, RunsALinkedNodeWithParamsAndTimestamps) {
  auto runner = testing::NodeRunner::of<Scale>("scale");
  runner.params("{factor: 3}").push<double>("in", 2.0, 10).push<double>("in", 5.0, 20);
  const auto r = runner.run();
  ASSERT_TRUE(r.ok) << r.error;
  const auto& out = runner.outputs("out");
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].get<double>(), 6.0);
  EXPECT_EQ(out[1].get<double>(), 15.0);
  EXPECT_EQ(out[0].timestamp(), 10);
  EXPECT_EQ(out[1].timestamp(), 20);
}

TEST(NodeRunner, OptionalInputsArePresentOnlyWherePushed) {
  auto runner = testing::NodeRunner::of<Scale>("scale");
  runner.push<double>("in", 1.0, 1).push<double>("in", 1.0, 2).push<double>("bias", 100.0, 2);
  ASSERT_TRUE(runner.run().ok);
  const auto& out = runner.outputs("out");
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].get<double>(), 2.0);
  EXPECT_EQ(out[1].get<double>(), 102.0);
}

TEST(NodeRunner, ABadParameterIsReportedWithItsDiagnostic) {
  auto runner = testing::NodeRunner::of<Scale>("scale");
  runner.params("{factr: 3}").push<double>("in", 1.0, 1);
  try {
    runner.run();
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("unknown parameter 'factr' for type 'scale' (did you mean 'factor'?)"),
              std::string::npos)
        << e.what();
  }
}

TEST(NodeRunner, RunsANodeFromAPluginLibrary) {
  testing::NodeRunner runner("affine", {GRASPFLOW_TEST_PLUGIN_DIR});
  runner.params("{factor: -1, offset: 4}");
  for (int i = 0; i < 5; ++i) runner.push<std::int64_t>("in", i, i * 1000);
  ASSERT_TRUE(runner.run().ok);
  const auto& out = runner.outputs("out");
  ASSERT_EQ(out.size(), 5u);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(out[i].get<std::int64_t>(), 4 - i);
}

TEST(NodeRunner, ANodeFailureIsInTheResult) {
  testing::NodeRunner runner("fail", {GRASPFLOW_TEST_PLUGIN_DIR});
  runner.params("{fail_on: [1]}").push<std::int64_t>("in", 7, 1).push<std::int64_t>("in", 8, 2);
  const auto r = runner.run();
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("injected failure on value 8"), std::string::npos) << r.error;
  EXPECT_EQ(runner.outputs("out").size(), 1u);
}

TEST(NodeRunner, CapturesWhatTheNodeLogs) {
  class Talker : public Node {
   public:
    static Contract describe() {
      Contract c("logs");
      c.input<double>("in", "value");
      return c;
    }
    void process(NodeContext& ctx) override {
      ctx.log(LogLevel::Warn, "saw " + std::to_string(static_cast<int>(ctx.in<double>("in"))));
    }
  };
  auto runner = testing::NodeRunner::of<Talker>("talker");
  runner.push<double>("in", 4.0, 1).push<double>("in", 5.0, 2);
  ASSERT_TRUE(runner.run().ok);
  ASSERT_EQ(runner.logs().size(), 2u);
  EXPECT_EQ(runner.logs()[1].message, "saw 5");
  EXPECT_EQ(runner.logs()[1].level, LogLevel::Warn);
}

TEST(NodeRunner, RunsASourceForNFrames) {
  testing::NodeRunner runner("counter", {GRASPFLOW_TEST_PLUGIN_DIR});
  runner.params("{count: -1, step_ns: 5}").frames(4);
  ASSERT_TRUE(runner.run().ok);
  const auto& out = runner.outputs("value");
  ASSERT_EQ(out.size(), 4u);
  EXPECT_EQ(out[3].get<std::int64_t>(), 3);
  EXPECT_EQ(out[3].timestamp(), 15);
}

TEST(Packet, GetWithTheWrongTypeNamesBothTypes) {
  const Packet p = Packet::make<double>(1.5, 7);
  EXPECT_TRUE(p.holds<double>());
  try {
    p.get<int>();
    FAIL();
  } catch (const PacketTypeError& e) {
    EXPECT_STREQ(e.what(), "packet at t=7 holds double, not int");
  }
  EXPECT_THROW(Packet().get<double>(), PacketTypeError);
  EXPECT_EQ(p.at(9).timestamp(), 9);
  EXPECT_EQ(p.at(9).share<double>().get(), p.share<double>().get()) << "re-stamping shares the payload";
}

}  // namespace
}  // namespace graspflow::test
