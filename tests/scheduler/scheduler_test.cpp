// Scheduler behaviour: data flow, synchronisation policies, queues, back edges, errors, stopping.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <fstream>
#include <thread>

#include "graph_runner.hpp"

namespace graspflow::test {
namespace {

TEST(Scheduler, ChainComputesEveryValueInOrder) {
  const auto r = run(R"(
graph: chain
nodes:
  src: {type: counter, params: {count: 100}}
  f: {type: affine, params: {factor: 2, offset: 1}}
  rec: {type: record}
edges: [src.value -> f.in, f.out -> rec.in]
)");
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.report.frames, 100);
  const auto& v = metric(r, "value");
  EXPECT_EQ(v.count, 100);
  EXPECT_DOUBLE_EQ(v.sum, 100.0 * 100.0);  // sum of 2i+1 for i < 100
  EXPECT_DOUBLE_EQ(v.min, 1);
  EXPECT_DOUBLE_EQ(v.max, 199);
  EXPECT_EQ(r.report.nodes.at("f").latency.count, 100);
  EXPECT_EQ(r.report.edges.at("src.value -> f.in").pushed, 100);
  EXPECT_EQ(r.report.end_to_end.count, 100);
  EXPECT_DOUBLE_EQ(metric(r, "value_seen").max, 100) << "metrics recorded in stop() reach the report";
}

// A diamond with a join, a back edge and uneven work: the recorded sequence (checksum) must not
// depend on the number of threads or on pipelining depth.
const char* kDiamond = R"(
graph: diamond
max_in_flight: 8
nodes:
  src: {type: counter, params: {count: 300}}
  a: {type: affine, params: {factor: 3, work_us: 20}}
  b: {type: affine, params: {factor: 5, offset: 1, work_us: 5}}
  join: {type: sum}
  acc: {type: accumulate}
  rec: {type: record}
edges:
  - src.value -> a.in
  - src.value -> b.in
  - a.out -> join.a
  - b.out -> join.b
  - join.out -> acc.in
  - {from: acc.out, to: acc.previous, back_edge: true}
  - acc.out -> rec.in
)";

TEST(Scheduler, DeterministicAcrossThreadCounts) {
  const auto r1 = run(kDiamond, 1);
  ASSERT_TRUE(r1.ok) << r1.error;
  const double checksum = metric(r1, "value_checksum").max;
  // Running total of (3i) + (5i + 1) = 8i + 1 over i < 300.
  EXPECT_DOUBLE_EQ(metric(r1, "value").max, 8.0 * 299 * 300 / 2 + 300);
  for (int threads : {2, 8}) {
    const auto r = run(kDiamond, threads);
    ASSERT_TRUE(r.ok) << r.error;
    EXPECT_EQ(metric(r, "value").count, 300) << threads << " threads";
    EXPECT_DOUBLE_EQ(metric(r, "value").max, metric(r1, "value").max) << threads << " threads";
    EXPECT_DOUBLE_EQ(metric(r, "value").sum, metric(r1, "value").sum) << threads << " threads";
    EXPECT_DOUBLE_EQ(metric(r, "value_checksum").max, checksum) << threads << " threads";
  }
}

TEST(Scheduler, ExactSyncPairsEqualTimestampsAndSkipsEmptyFrames) {
  // b emits nothing on every 3rd frame: the join is skipped there, not fed a stale value.
  const auto r = run(R"(
graph: exact
nodes:
  a: {type: counter, params: {count: 20}}
  b: {type: counter, params: {count: 20, skip_every: 3}}
  join: {type: sum}
  rec: {type: record}
edges: [a.value -> join.a, b.value -> join.b, join.out -> rec.in]
)",
                     2);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(metric(r, "value").count, 14);
  EXPECT_EQ(r.report.nodes.at("join").skipped, 6);
  double expected = 0;
  for (int i = 0; i < 20; ++i)
    if (i % 3 != 2) expected += 2 * i;
  EXPECT_DOUBLE_EQ(metric(r, "value").sum, expected);
}

TEST(Scheduler, ExactSyncDropsUnmatchedTimestamps) {
  // a at 1 ms, b at 2 ms: only the even milliseconds meet; a's odd ones are counted as dropped.
  const auto r = run(R"(
graph: exact_rates
nodes:
  a: {type: counter, params: {count: 20, step_ns: 1000000}}
  b: {type: counter, params: {count: 10, step_ns: 2000000}}
  join: {type: sum}
  rec: {type: record}
edges: [a.value -> join.a, b.value -> join.b, join.out -> rec.in]
)");
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(metric(r, "value").count, 10);
  EXPECT_EQ(r.report.edges.at("a.value -> join.a").dropped, 10);
  EXPECT_EQ(r.report.edges.at("b.value -> join.b").dropped, 0);
  double expected = 0;
  for (int j = 0; j < 10; ++j) expected += 2 * j + j;  // a = 2j at t = 2j ms, b = j
  EXPECT_DOUBLE_EQ(metric(r, "value").sum, expected);
}

TEST(Scheduler, NearestSyncPicksTheClosestPacketWithinTolerance) {
  // A 30 Hz camera (primary) against a 100 Hz sensor: each frame takes the sensor sample nearest
  // in time, which is never more than 5 ms away.
  for (int threads : {1, 2}) {
    const auto r = run(R"(
graph: nearest
nodes:
  cam: {type: counter, params: {count: 30, step_ns: 33333333}}
  imu: {type: counter, params: {count: 110, step_ns: 10000000}}
  join: {type: sum, sync: {policy: nearest, tolerance_ms: 6, primary: a}}
  rec: {type: record}
edges: [cam.value -> join.a, imu.value -> join.b, join.out -> rec.in]
)",
                       threads);
    ASSERT_TRUE(r.ok) << r.error;
    double expected = 0;
    for (int i = 0; i < 30; ++i) expected += i + std::round(i * 33333333.0 / 10000000.0);
    EXPECT_EQ(metric(r, "value").count, 30) << threads;
    EXPECT_DOUBLE_EQ(metric(r, "value").sum, expected) << threads;
    EXPECT_DOUBLE_EQ(metric(r, "value_ts").max, 29 * 33333333.0) << "outputs carry the primary's timestamp";
  }
}

TEST(Scheduler, NearestSyncDropsPrimaryPacketsWithNothingInTolerance) {
  // The sensor stops at 95 ms: camera frames after ~100 ms have no partner within 2 ms.
  const auto r = run(R"(
graph: nearest_gap
nodes:
  cam: {type: counter, params: {count: 10, step_ns: 20000000}}
  imu: {type: counter, params: {count: 20, step_ns: 5000000}}
  join: {type: sum, sync: {policy: nearest, tolerance_ms: 2}}
  rec: {type: record}
edges: [cam.value -> join.a, imu.value -> join.b, join.out -> rec.in]
)");
  ASSERT_TRUE(r.ok) << r.error;
  // cam at 0..180 ms; imu at 0..95 ms: cam frames 0..4 (0-80 ms) match exactly; 100+ ms do not.
  EXPECT_EQ(metric(r, "value").count, 5);
}

TEST(Scheduler, LatestSyncFiresOncePerPrimaryPacketWithTheNewestOtherValue) {
  const auto r = run(R"(
graph: latest
nodes:
  slow: {type: counter, params: {count: 5, step_ns: 10000000, period_ms: 20}}
  fast: {type: counter, params: {count: 50, step_ns: 1000000, period_ms: 1}}
  join: {type: sum, sync: {policy: latest, primary: a}}
  rec: {type: record}
edges: [slow.value -> join.a, fast.value -> join.b, join.out -> rec.in]
)",
                     2);
  ASSERT_TRUE(r.ok) << r.error;
  // Each of the 5 primary packets fires once (when `fast` had a value yet), and never with a
  // value of `fast` from the future of the run. Both sources are paced in real time (`slow`'s
  // first packet comes 20 ms after `fast`'s first): unpaced, a loaded machine could deliver all
  // of `slow` before any of `fast` (seen once under ThreadSanitizer: 0 fires).
  EXPECT_LE(metric(r, "value").count, 5);
  EXPECT_GE(metric(r, "value").count, 4);
  EXPECT_LE(metric(r, "value").max, 4 + 49);
  // What `fast` sends after the last primary packet is never used: counted when join finishes.
  EXPECT_LT(r.report.edges.at("fast.value -> join.b").dropped, 50);
}

TEST(Scheduler, BlockingQueueAppliesBackPressureWithoutLoss) {
  const auto r = run(R"(
graph: block
nodes:
  src: {type: counter, params: {count: 60}}
  rec: {type: record, params: {sleep_ms: 1}}
edges:
  - {from: src.value, to: rec.in, queue: 2, policy: block}
)",
                     2, -1, 16);
  ASSERT_TRUE(r.ok) << r.error;
  const auto& e = r.report.edges.at("src.value -> rec.in");
  EXPECT_EQ(e.dropped, 0);
  EXPECT_LE(e.max_queued, 2);
  EXPECT_EQ(metric(r, "value").count, 60);
}

TEST(Scheduler, LatestQueueDropsOldestAndCountsEveryDrop) {
  const auto r = run(R"(
graph: drop
nodes:
  src: {type: counter, params: {count: 200}}
  rec: {type: record, params: {sleep_ms: 1}}
edges:
  - {from: src.value, to: rec.in, queue: 2, policy: latest}
)",
                     2, -1, 1000);
  ASSERT_TRUE(r.ok) << r.error;
  const auto& e = r.report.edges.at("src.value -> rec.in");
  EXPECT_GT(e.dropped, 0);
  EXPECT_LE(e.max_queued, 2);
  EXPECT_EQ(e.pushed, 200);
  EXPECT_EQ(metric(r, "value").count + e.dropped, 200) << "every packet is either consumed or counted";
  EXPECT_DOUBLE_EQ(metric(r, "value").max, 199) << "the newest packet survives";
}

TEST(Scheduler, BackEdgeCarriesFrameTToFrameTPlusOne) {
  // A loop through two nodes: acc(t) = src(t) + 2 * acc(t-1).
  const char* yaml = R"(
graph: loop
max_in_flight: 8
nodes:
  src: {type: counter, params: {count: 20}}
  acc: {type: accumulate}
  dbl: {type: affine, params: {factor: 2}}
  rec: {type: record}
edges:
  - src.value -> acc.in
  - acc.out -> dbl.in
  - {from: dbl.out, to: acc.previous, back_edge: true}
  - acc.out -> rec.in
)";
  double acc = 0, sum = 0;
  for (int i = 0; i < 20; ++i) {
    acc = i + 2 * acc;
    sum += acc;
  }
  for (int threads : {1, 2, 8}) {
    const auto r = run(yaml, threads);
    ASSERT_TRUE(r.ok) << r.error;
    EXPECT_DOUBLE_EQ(metric(r, "value").max, acc) << threads;
    EXPECT_DOUBLE_EQ(metric(r, "value").sum, sum) << threads;
  }
}

TEST(Scheduler, OnErrorStopNamesGraphNodeTypeAndTimestampAndStopsEveryNode) {
  const std::string stop_file = ::testing::TempDir() + "on_error_stop.txt";
  std::remove(stop_file.c_str());
  const auto r = run(R"(
graph: failing
nodes:
  src: {type: counter, params: {count: 50}}
  f: {type: fail, params: {fail_on: [3]}}
  rec: {type: record, params: {stop_file: )" + stop_file + R"(}}
edges: [src.value -> f.in, f.out -> rec.in]
)",
                     2);
  EXPECT_FALSE(r.ok);
  // The position first, as the loader's diagnostics give it.
  EXPECT_EQ(r.error, "<test>:5:3: graph 'failing': node 'f' (type 'fail') failed at timestamp 3000000: injected failure on value 3");
  EXPECT_LT(r.report.frames, 50) << "the run stopped early";
  std::ifstream in(stop_file);
  int seen = -1;
  in >> seen;
  // stop() ran on the sink; it saw at most the three values before the failure (with 2 threads a
  // value may still be queued when the run aborts, and an abort does not drain).
  EXPECT_GE(seen, 0) << "stop() did not run on the sink";
  EXPECT_LE(seen, 3);
}

TEST(Scheduler, OnErrorSkipCountsTheErrorAndGoesOn) {
  const auto r = run(R"(
graph: skipping
nodes:
  src: {type: counter, params: {count: 50}}
  f: {type: fail, params: {fail_on: [3, 7]}, on_error: skip}
  rec: {type: record}
edges: [src.value -> f.in, f.out -> rec.in]
)",
                     2);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.report.nodes.at("f").errors, 2);
  EXPECT_EQ(metric(r, "value").count, 48);
  EXPECT_DOUBLE_EQ(metric(r, "value").sum, 49 * 50 / 2 - 3 - 7);
}

TEST(Scheduler, StartFailureStopsTheNodesAlreadyStarted) {
  const std::string stop_file = ::testing::TempDir() + "start_fail.txt";
  std::remove(stop_file.c_str());
  const auto r = run(R"(
graph: no_device
nodes:
  src: {type: counter}
  f: {type: fail, params: {fail_start: true}}
  rec: {type: record, params: {stop_file: )" + stop_file + R"(}}
edges: [src.value -> f.in, f.out -> rec.in]
)");
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.error, "<test>:5:3: graph 'no_device': node 'f' (type 'fail') failed to start: cannot open device");
  EXPECT_FALSE(std::ifstream(stop_file).good()) << "rec was never started, so it is not stopped";
  EXPECT_EQ(r.report.metrics.count("value"), 0u) << "nothing ran";
}

TEST(Scheduler, FrameLimitStopsEndlessSources) {
  const auto r = run(R"(
graph: endless
nodes:
  src: {type: counter, params: {count: -1}}
  rec: {type: record}
edges: [src.value -> rec.in]
)",
                     2, 25);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.report.frames, 25);
  EXPECT_EQ(metric(r, "value").count, 25);
}

TEST(Scheduler, ANodeCanEndTheRunLikeExhaustedSources) {
  const auto r = run(R"(
graph: ends_itself
nodes:
  src: {type: counter, params: {count: -1, period_ms: 1}}
  rec: {type: record, params: {end_after: 10}}
edges: [src.value -> rec.in]
)",
                     2);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_FALSE(r.interrupted);
  // The frames in flight when the sink asked still arrive; then the endless source is finished.
  EXPECT_GE(r.report.frames, 10);
  EXPECT_LE(r.report.frames, 10 + 8);
  EXPECT_EQ(metric(r, "value").count, r.report.frames) << "every frame produced was drained to the sink";
}

TEST(Scheduler, InterruptDrainsAndStopsCleanly) {
  const std::string stop_file = ::testing::TempDir() + "interrupt.txt";
  std::remove(stop_file.c_str());
  auto g = load(R"(
graph: live
nodes:
  src: {type: counter, params: {count: -1, period_ms: 1}}
  rec: {type: record, params: {stop_file: )" + stop_file + R"(}}
edges: [src.value -> rec.in]
)");
  ASSERT_TRUE(g);
  std::atomic<int> interrupt{0};
  RunOptions opt;
  opt.threads = 2;
  opt.interrupt = &interrupt;
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    interrupt = 1;
  });
  const auto r = run_graph(*g, opt);
  stopper.join();
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_TRUE(r.interrupted);
  EXPECT_GT(r.report.frames, 0);
  std::ifstream in(stop_file);
  std::int64_t seen = -1;
  in >> seen;
  EXPECT_EQ(seen, r.report.frames) << "every frame produced before the interrupt was drained to the sink";
}

TEST(Scheduler, MaxInFlightBoundsFramesInTheGraph) {
  const auto r = run(R"(
graph: bounded
nodes:
  src: {type: counter, params: {count: 40}}
  a: {type: affine, params: {sleep_ms: 0.2}}
  b: {type: affine, params: {sleep_ms: 0.2}}
  rec: {type: record}
edges:
  - {from: src.value, to: a.in, queue: 100}
  - {from: a.out, to: b.in, queue: 100}
  - {from: b.out, to: rec.in, queue: 100}
)",
                     4, -1, 1);
  ASSERT_TRUE(r.ok) << r.error;
  for (const auto& [name, e] : r.report.edges) EXPECT_LE(e.max_queued, 1) << name;
  EXPECT_EQ(metric(r, "value").count, 40);
}

TEST(Scheduler, SourcesOfDifferentLengthsFinishWithoutStalling) {
  const auto r = run(R"(
graph: uneven
nodes:
  a: {type: counter, params: {count: 5}}
  b: {type: counter, params: {count: 10}}
  join: {type: sum}
  rec: {type: record}
edges: [a.value -> join.a, b.value -> join.b, join.out -> rec.in]
)",
                     2);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(metric(r, "value").count, 5);
  EXPECT_EQ(r.report.frames, 10);
}

TEST(Scheduler, EmittingTheWrongTypeIsANodeErrorNamingBothTypes) {
  const auto r = run(R"(
graph: wrong
nodes:
  src: {type: counter, params: {count: 3}}
  w: {type: wrong_type}
  rec: {type: record}
edges: [src.value -> w.in, w.out -> rec.in]
)");
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("node 'w': output 'out' is declared long but got a packet of double"), std::string::npos)
      << r.error;
}

TEST(Scheduler, ParallelBranchesRunConcurrently) {
  // Two branches that sleep 5 ms per frame: with 2 threads a frame costs ~5 ms, not ~10 ms.
  // Asserted on counts of overlapping work, not on time: the sum of node latencies exceeds the
  // wall time only if the branches overlapped.
  const auto r = run(R"(
graph: branches
nodes:
  src: {type: counter, params: {count: 20}}
  a: {type: affine, params: {sleep_ms: 5}}
  b: {type: affine, params: {sleep_ms: 5}}
  join: {type: sum}
  rec: {type: record}
edges: [src.value -> a.in, src.value -> b.in, a.out -> join.a, b.out -> join.b, join.out -> rec.in]
)",
                     2);
  ASSERT_TRUE(r.ok) << r.error;
  const double busy_s = (r.report.nodes.at("a").latency.mean_ms * 20 + r.report.nodes.at("b").latency.mean_ms * 20) / 1e3;
  EXPECT_GT(busy_s, r.report.wall_s * 1.2) << "branches did not overlap";
}


// Workers and short nodes (scheduler.cpp: hand_off_more). A node that has been short for a while
// gets the next ready task kept for its own worker rather than another worker woken for it; if
// it then blocks after all, an idle worker takes the waiting task within its idle wait (50 ms).
// Here one source feeds `w` and `sig`: when a worker takes w's frame, sig's of the same frame is
// the task kept for it, and at its 21st call `w` waits for that very task to run. It must come
// quickly, not when `w` gives up (5 s). Both declaration orders, so either node goes first.
TEST(Scheduler, AShortNodeThatBlocksDoesNotHoldBackWhatItWaitsFor) {
  for (int threads : {2, 3}) {
    for (bool wait_first : {true, false}) {
      const std::string name = "hostage" + std::to_string(threads) + (wait_first ? "w" : "s");
      const std::string w = "  w: {type: rendezvous, params: {name: " + name + ", role: wait, at: 20}}\n";
      const std::string sig = "  sig: {type: rendezvous, params: {name: " + name + ", role: signal}}\n";
      const auto r = run(R"(
graph: hostage
nodes:
  src: {type: counter, params: {count: 40}}
)" + (wait_first ? w + sig : sig + w) + R"(  r1: {type: record}
  r2: {type: record}
edges: [src.value -> w.in, src.value -> sig.in, w.out -> r1.in, sig.out -> r2.in]
)",
                         threads);
      ASSERT_TRUE(r.ok) << r.error;
      EXPECT_LT(metric(r, "rendezvous_waited_ms").max, 1000) << threads << " threads";
      EXPECT_EQ(r.report.nodes.at("sig").latency.count, 40);
    }
  }
}

// Idle workers are woken for work that is there, and not for short tasks one worker can run in a
// row: a chain of short nodes with 4 threads switches threads (voluntary context switches of the
// process, a count, not a time) far fewer times than it has invocations. Waking a worker on every
// pick, as the scheduler did, made it about one switch per invocation.
TEST(Scheduler, ShortNodesDoNotWakeIdleWorkersForEveryInvocation) {
  const char* chain = R"(
graph: short_chain
nodes:
  src: {type: counter, params: {count: 3000}}
  a: {type: affine, params: {factor: 2}}
  b: {type: affine, params: {factor: 3}}
  rec: {type: record}
edges: [src.value -> a.in, a.out -> b.in, b.out -> rec.in]
)";
  auto switches = [] {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return u.ru_nvcsw;
  };
  const long before = switches();
  const auto r = run(chain, 4);
  const long used = switches() - before;
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(metric(r, "value").count, 3000);
  const long invocations = 4 * 3000;
  std::printf("%ld voluntary context switches for %ld invocations\n", used, invocations);
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  // The sanitizers' runtimes change the count with the machine (on one 2-core machine 4 500-8 000
  // under ASan and TSan, with node tasks of 0.01 ms; under 3 000 on another): the bound is checked
  // in the Release build, the sanitizers check the same run for memory errors and races.
  GTEST_SKIP() << "the context-switch bound is checked in the Release build";
#endif
  // Release: ~25; waking on every pick: ~10 000.
  EXPECT_LT(used, invocations / 4) << used << " voluntary context switches for " << invocations << " invocations";
}

}  // namespace
}  // namespace graspflow::test
