// Node types for the framework's own tests (loader, scheduler, CLI). Built as a real plugin
// library into build/lib/graspflow/test-plugins, so the tests go through the real loader.
#include <atomic>
#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "graspflow/plugin.hpp"
#include "graspflow/types/image.hpp"

namespace gf = graspflow;

namespace {

void busy_wait_us(double us) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double, std::micro>(us);
  while (std::chrono::steady_clock::now() < end) {
  }
}

// Emits 0, 1, 2, ... at timestamps start_ns + i * step_ns.
class Counter : public gf::Node {
 public:
  static gf::Contract describe() {
    gf::Contract c("test source: counts");
    c.output<std::int64_t>("value", "the invocation index");
    c.param<std::int64_t>("count", 10, "values to emit; -1: forever").at_least(-1);
    c.param<std::int64_t>("step_ns", 1000000, "timestamp step").at_least(1);
    c.param<std::int64_t>("start_ns", 0, "first timestamp");
    c.param<double>("period_ms", 0.0, "sleep per value (a real-time source)").at_least(0);
    c.param<std::int64_t>("skip_every", 0, "emit nothing on every n-th frame (0: never)").at_least(0);
    return c;
  }
  void process(gf::NodeContext& ctx) override {
    const auto& p = ctx.params();
    const std::int64_t i = ctx.invocation();
    if (p.get<std::int64_t>("count") >= 0 && i >= p.get<std::int64_t>("count")) return ctx.close();
    if (p.get<double>("period_ms") > 0)
      std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(p.get<double>("period_ms")));
    ctx.set_timestamp(p.get<std::int64_t>("start_ns") + i * p.get<std::int64_t>("step_ns"));
    const std::int64_t skip = p.get<std::int64_t>("skip_every");
    if (skip > 0 && i % skip == skip - 1) return;
    ctx.emit<std::int64_t>("value", i);
  }
};

class Passthrough : public gf::Node {
 public:
  static gf::Contract describe() {
    gf::Contract c("test: forwards its input");
    c.input<gf::AnyType>("in", "anything");
    c.output<gf::AnyType>("out", "the same packet");
    return c;
  }
  void process(gf::NodeContext& ctx) override { ctx.emit("out", ctx.input("in")); }
};

// out = in * factor + offset, optionally burning CPU for work_us (benchmarks, parallelism tests).
class Affine : public gf::Node {
 public:
  static gf::Contract describe() {
    gf::Contract c("test: integer affine map");
    c.input<std::int64_t>("in", "value");
    c.output<std::int64_t>("out", "in * factor + offset");
    c.param<std::int64_t>("factor", 1, "multiplier");
    c.param<std::int64_t>("offset", 0, "added");
    c.param<double>("work_us", 0.0, "CPU time to burn per call").range(0, 1e6);
    c.param<double>("sleep_ms", 0.0, "time to sleep per call").range(0, 1e4);
    return c;
  }
  void process(gf::NodeContext& ctx) override {
    const auto& p = ctx.params();
    if (p.get<double>("work_us") > 0) busy_wait_us(p.get<double>("work_us"));
    if (p.get<double>("sleep_ms") > 0)
      std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(p.get<double>("sleep_ms")));
    ctx.emit<std::int64_t>("out", ctx.in<std::int64_t>("in") * p.get<std::int64_t>("factor") + p.get<std::int64_t>("offset"));
  }
};

// out = a + b (+ c when present). Optional `c` may be fed by a back edge.
class Sum : public gf::Node {
 public:
  static gf::Contract describe() {
    gf::Contract c("test: adds its inputs");
    c.input<std::int64_t>("a", "first");
    c.input<std::int64_t>("b", "second");
    c.optional_input<std::int64_t>("c", "added when present");
    c.output<std::int64_t>("out", "a + b (+ c)");
    return c;
  }
  void process(gf::NodeContext& ctx) override {
    std::int64_t v = ctx.in<std::int64_t>("a") + ctx.in<std::int64_t>("b");
    if (ctx.has("c")) v += ctx.in<std::int64_t>("c");
    ctx.emit("out", v);
  }
};

// Running total with an optional back-edge input: out = in + previous (the value fed back).
class Accumulate : public gf::Node {
 public:
  static gf::Contract describe() {
    gf::Contract c("test: adds the previous frame's output (back edge) to its input");
    c.input<std::int64_t>("in", "value");
    c.optional_input<std::int64_t>("previous", "the last output, through a back edge");
    c.output<std::int64_t>("out", "in + previous");
    return c;
  }
  void process(gf::NodeContext& ctx) override {
    std::int64_t v = ctx.in<std::int64_t>("in");
    if (ctx.has("previous")) v += ctx.in<std::int64_t>("previous");
    ctx.emit("out", v);
  }
};

// Sink: records `value` and a checksum of the sequence (order-sensitive) as named metrics.
class Record : public gf::Node {
 public:
  static gf::Contract describe() {
    gf::Contract c("test sink: records values");
    c.input<std::int64_t>("in", "value");
    c.param<std::string>("metric", "value", "name of the metric to record");
    c.param<double>("sleep_ms", 0.0, "time to sleep per call (a slow consumer)").range(0, 1e4);
    c.param<std::string>("stop_file", "", "stop() writes the number of values seen into this file");
    c.param<std::int64_t>("end_after", 0, "end the run (NodeContext::end_run) after this many values (0: never)").at_least(0);
    c.param<std::string>("first_file", "", "the first value is written into this file (a test waits for a running graph)");
    return c;
  }
  void process(gf::NodeContext& ctx) override {
    ++seen_;
    if (seen_ == ctx.params().get<std::int64_t>("end_after")) ctx.end_run();
    if (seen_ == 1 && !ctx.params().get<std::string>("first_file").empty())
      std::ofstream(ctx.params().get<std::string>("first_file")) << ctx.in<std::int64_t>("in") << "\n";
    if (ctx.params().get<double>("sleep_ms") > 0)
      std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(ctx.params().get<double>("sleep_ms")));
    const std::int64_t v = ctx.in<std::int64_t>("in");
    checksum_ = (checksum_ * 1000003u + static_cast<std::uint64_t>(v) + 7u) % 1000000007u;
    ctx.record(ctx.params().get<std::string>("metric"), static_cast<double>(v));
    ctx.record(ctx.params().get<std::string>("metric") + "_ts", static_cast<double>(ctx.timestamp()));
    ctx.record(ctx.params().get<std::string>("metric") + "_checksum", static_cast<double>(checksum_));
  }
  void stop(gf::NodeContext& ctx) override {
    ctx.record(ctx.params().get<std::string>("metric") + "_seen", static_cast<double>(seen_));
    const std::string path = ctx.params().get<std::string>("stop_file");
    if (!path.empty()) std::ofstream(path) << seen_ << "\n";
  }

 private:
  std::uint64_t checksum_ = 0;
  std::int64_t seen_ = 0;
};

// Throws on the invocations listed in `fail_on`.
class Fail : public gf::Node {
 public:
  static gf::Contract describe() {
    gf::Contract c("test: throws on chosen invocations");
    c.input<std::int64_t>("in", "value");
    c.output<std::int64_t>("out", "the value, when not failing");
    c.param<std::vector<std::int64_t>>("fail_on", std::vector<std::int64_t>{3}, "invocations that throw");
    c.param<bool>("fail_start", false, "throw in start()");
    return c;
  }
  void start(gf::NodeContext& ctx) override {
    if (ctx.params().get<bool>("fail_start")) throw std::runtime_error("cannot open device");
  }
  void process(gf::NodeContext& ctx) override {
    for (auto i : ctx.params().get<std::vector<std::int64_t>>("fail_on"))
      if (i == ctx.invocation()) throw std::runtime_error("injected failure on value " + std::to_string(ctx.in<std::int64_t>("in")));
    ctx.emit("out", ctx.in<std::int64_t>("in"));
  }
};

// A node with every kind of parameter (loader tests).
class Configurable : public gf::Node {
 public:
  static gf::Contract describe() {
    gf::Contract c("test: parameter kinds");
    c.input<std::int64_t>("in", "value");
    c.primary_output<std::int64_t>("out", "the value");
    c.output<std::int64_t>("debug", "the value again");
    c.required_param<std::string>("model", "required path");
    c.param<std::string>("mode", "fast", "a choice").one_of({"fast", "accurate"});
    c.param<std::int64_t>("kernel", 5, "odd size").range(1, 99);
    c.param<double>("sigma", 1.6, "scale").range(0.1, 10);
    c.param<bool>("enabled", true, "a flag");
    c.param<std::vector<double>>("offset", std::vector<double>{0, 0, 0}, "xyz");
    c.param<std::vector<std::string>>("labels", std::vector<std::string>{}, "names");
    c.param<std::int64_t>("window", 3, "odd window").odd();
    c.param<std::vector<double>>("pose", std::vector<double>{0, 0, 0, 0, 0, 0}, "x y z roll pitch yaw").size(6);
    c.param<std::vector<double>>("range", std::vector<double>{0, 1}, "lower, upper")
        .check<std::vector<double>>([](const std::vector<double>& v) { return v.size() == 2 && v[0] < v[1]; },
                                    "needs [lower, upper] with lower < upper");
    c.param<std::string>("calibration", "", "an input file (relative to the graph)").file();
    c.param<std::string>("data_dir", "", "an input directory").directory();
    return c;
  }
  void process(gf::NodeContext& ctx) override { ctx.emit("out", ctx.in<std::int64_t>("in")); }
};

}  // namespace

// ---------------------------------------------------------------- resources
// Named namespace: the types a resource provides are compared by name across libraries, and
// types of an anonymous namespace have no name to compare.
namespace test_resources {

// A shared counter; every create and destroy is appended to a log file when `log` is set, so the
// tests see the order of resource and node life cycles across the plugin boundary.
// Nodes naming one resource may run at the same time on different threads: the object guards
// itself, as every shared resource must.
struct Store {
  std::mutex mutex;
  std::int64_t value = 0;
  std::string name, log;
  std::shared_ptr<Store> parent;
  void note(const std::string& what) {
    if (log.empty()) return;
    std::lock_guard<std::mutex> lock(mutex);
    std::ofstream(log, std::ios::app) << what << " " << name << "\n";
  }
  ~Store() { note("destroy"); }
};
struct Other {};

struct StoreResource {
  static gf::Contract describe() {
    gf::Contract c("test resource: a counter shared by the nodes that name it");
    c.provides<Store>();
    c.param<std::int64_t>("start", 0, "initial value");
    c.param<bool>("fail", false, "creation throws");
    c.param<std::string>("log", "", "append create/destroy lines to this file");
    c.resource<Store>("parent", "", "another store this one needs (optional)");
    return c;
  }
  static std::shared_ptr<Store> create(gf::ResourceContext& ctx) {
    if (ctx.params().get<bool>("fail")) throw std::runtime_error("the device did not answer");
    auto s = std::make_shared<Store>();
    s->value = ctx.params().get<std::int64_t>("start");
    s->name = ctx.resource_name();
    s->log = ctx.params().get<std::string>("log");
    if (ctx.has_resource("parent")) s->parent = ctx.shared_resource<Store>("parent");
    s->note("create");
    return s;
  }
};

}  // namespace test_resources

namespace {
using test_resources::Store;
using test_resources::StoreResource;

struct OtherResource {
  static gf::Contract describe() {
    gf::Contract c("test resource: something else");
    c.provides<test_resources::Other>();
    return c;
  }
  static std::shared_ptr<test_resources::Other> create(gf::ResourceContext&) {
    return std::make_shared<test_resources::Other>();
  }
};

// Adds its input to the store; records the store's value; notes start and stop in the store's log.
class StoreUser : public gf::Node {
 public:
  static gf::Contract describe() {
    gf::Contract c("test: uses a store resource");
    c.input<std::int64_t>("in", "value to add");
    c.resource<Store>("store", "store", "the store");
    return c;
  }
  void start(gf::NodeContext& ctx) override { ctx.resource<Store>("store").note("start " + ctx.node_name()); }
  void process(gf::NodeContext& ctx) override {
    Store& s = ctx.resource<Store>("store");
    std::int64_t now = 0;
    {
      std::lock_guard<std::mutex> lock(s.mutex);
      now = s.value += ctx.in<std::int64_t>("in");
    }
    ctx.record("store_value", static_cast<double>(now));
    ctx.record("store_address", static_cast<double>(reinterpret_cast<std::uintptr_t>(&s) % 1000003));
  }
  void stop(gf::NodeContext& ctx) override { ctx.resource<Store>("store").note("stop " + ctx.node_name()); }
};

// Logs the same warning (with a changing number) on every frame: the console must not.
class Chatter : public gf::Node {
 public:
  static gf::Contract describe() {
    gf::Contract c("test: logs a warning per value");
    c.input<std::int64_t>("in", "value");
    return c;
  }
  void process(gf::NodeContext& ctx) override {
    ctx.log(gf::LogLevel::Warn, "value " + std::to_string(ctx.in<std::int64_t>("in")) + " is old: ignored");
  }
};

class ImageSource : public gf::Node {
 public:
  static gf::Contract describe() {
    gf::Contract c("test source: black images");
    c.output<gf::Image>("image", "a 64x48 black image");
    c.param<std::int64_t>("count", 3, "images to emit");
    return c;
  }
  void process(gf::NodeContext& ctx) override {
    if (ctx.invocation() >= ctx.params().get<std::int64_t>("count")) return ctx.close();
    gf::Image img;
    img.mat = cv::Mat::zeros(48, 64, CV_8UC3);
    ctx.emit("image", img);
  }
};

class ImageSink : public gf::Node {
 public:
  static gf::Contract describe() {
    gf::Contract c("test sink: counts image pixels");
    c.input<gf::Image>("image", "an image");
    return c;
  }
  void process(gf::NodeContext& ctx) override {
    ctx.record("pixels", static_cast<double>(ctx.in<gf::Image>("image").mat.total()));
  }
};

// Only optional inputs: at least one must be connected.
class Maybe : public gf::Node {
 public:
  static gf::Contract describe() {
    gf::Contract c("test sink: counts whatever arrives");
    c.optional_input<std::int64_t>("x", "a value");
    c.optional_input<std::int64_t>("y", "another value");
    return c;
  }
  void process(gf::NodeContext& ctx) override { ctx.record("maybe", ctx.has("x") + ctx.has("y")); }
};

// Emits a packet of the wrong type on its declared output (runtime type check test).
class WrongType : public gf::Node {
 public:
  static gf::Contract describe() {
    gf::Contract c("test: emits a double on an int64 port");
    c.input<std::int64_t>("in", "value");
    c.output<std::int64_t>("out", "declared int64");
    return c;
  }
  void process(gf::NodeContext& ctx) override { ctx.emit<double>("out", 1.5); }
};

// A transform that moves with time: `child` at x = speed * t (t in ns) in `parent`, as a tf
// tree's robot link would; `latest` is t = 1000.
class MovingTransform final : public gf::TransformSource {
 public:
  MovingTransform(std::string parent, std::string child, double speed)
      : parent_(std::move(parent)), child_(std::move(child)), speed_(speed) {}
  std::optional<Eigen::Isometry3d> find(const std::string& target, const std::string& source,
                                        std::int64_t at) const override {
    const double t = at == kLatest ? 1000.0 : static_cast<double>(at);
    Eigen::Isometry3d parent_T_child = Eigen::Isometry3d::Identity();
    parent_T_child.translation().x() = speed_ * t;
    if (target == parent_ && source == child_) return parent_T_child;
    if (target == child_ && source == parent_) return parent_T_child.inverse();
    return std::nullopt;
  }
  std::vector<std::string> frames() const override { return {parent_, child_}; }

 private:
  std::string parent_, child_;
  double speed_;
};

struct MovingTransformResource {
  static gf::Contract describe() {
    gf::Contract c("test resource: a transform parent -> child moving along x with time");
    c.provides<gf::TransformSource>();
    c.param<std::string>("parent", "world", "parent frame");
    c.param<std::string>("child", "tool", "moving child frame");
    c.param<double>("speed", 1.0, "metres per ns of timestamp");
    return c;
  }
  static std::shared_ptr<gf::TransformSource> create(gf::ResourceContext& ctx) {
    return std::make_shared<MovingTransform>(ctx.params().get<std::string>("parent"), ctx.params().get<std::string>("child"),
                                             ctx.params().get<double>("speed"));
  }
};

// Records where the origin of `source` is in `target` at each timestamp (x, y, z metrics).
class FrameProbe : public gf::Node {
 public:
  static gf::Contract describe() {
    gf::Contract c("test sink: looks a transform up at the packet's timestamp");
    c.input<std::int64_t>("in", "any value (its timestamp is used)");
    c.param<std::string>("target", "world", "target frame");
    c.param<std::string>("source", "camera", "source frame");
    return c;
  }
  void process(gf::NodeContext& ctx) override {
    const auto& p = ctx.params();
    const Eigen::Vector3d o = ctx.frames().lookup(p.get<std::string>("target"), p.get<std::string>("source"),
                                                  ctx.timestamp()).translation();
    ctx.record("probe_x", o.x());
    ctx.record("probe_y", o.y());
  }
};

// Bridge contracts for the loader's split tests (transport "test"): they carry nothing.
template <gf::BridgeRole Role>
class IntBridge : public gf::Node {
 public:
  static gf::Contract describe() {
    gf::Contract c("test: an int64 bridge (loader tests only)");
    if (Role == gf::BridgeRole::Send) c.input<std::int64_t>("in", "value");
    else c.output<std::int64_t>("out", "value");
    c.bridge(Role, "test");
    c.param<std::string>("topic", "", "topic");
    c.param<std::int64_t>("queue", 4, "depth");
    c.param<std::string>("policy", "block", "block or latest");
    return c;
  }
  void process(gf::NodeContext& ctx) override {
    if (Role == gf::BridgeRole::Receive) ctx.close();
  }
};

// Two nodes of one graph that meet: `signal` counts its invocations under `name`; `wait`, at its
// invocation `at`, waits (at most timeout_ms) until the signal side has run more than `at` times
// and records how long as rendezvous_waited_ms. For the scheduler test of a short node that
// blocks after all while work it depends on waits for a worker.
class Rendezvous : public gf::Node {
 public:
  static gf::Contract describe() {
    gf::Contract c("test: waits, at one invocation, for another node's invocations");
    c.input<std::int64_t>("in", "value");
    c.output<std::int64_t>("out", "in");
    c.param<std::string>("name", "r", "the meeting's name");
    c.param<std::string>("role", "signal", "signal or wait").one_of({"signal", "wait"});
    c.param<std::int64_t>("at", 0, "the invocation of `wait` that waits").at_least(0);
    c.param<double>("timeout_ms", 5000.0, "longest wait").at_least(0);
    return c;
  }
  void process(gf::NodeContext& ctx) override {
    const auto& p = ctx.params();
    auto& count = counter(p.get<std::string>("name"));
    if (p.get<std::string>("role") == "signal") {
      ++count;
    } else if (ctx.invocation() == p.get<std::int64_t>("at")) {
      const auto t0 = std::chrono::steady_clock::now();
      const auto limit = std::chrono::duration<double, std::milli>(p.get<double>("timeout_ms"));
      while (count.load() <= p.get<std::int64_t>("at") && std::chrono::steady_clock::now() - t0 < limit)
        std::this_thread::sleep_for(std::chrono::microseconds(200));
      ctx.record("rendezvous_waited_ms", std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    ctx.emit<std::int64_t>("out", ctx.in<std::int64_t>("in"));
  }

 private:
  static std::atomic<std::int64_t>& counter(const std::string& name) {
    static std::mutex mu;
    static std::map<std::string, std::unique_ptr<std::atomic<std::int64_t>>> all;
    std::lock_guard<std::mutex> lock(mu);
    auto& c = all[name];
    if (!c) c = std::make_unique<std::atomic<std::int64_t>>(0);
    return *c;
  }
};

// For the cross-process edge benchmark: images stamped with the wall clock (ns since the epoch),
// optionally paced, and a sink that records how old each one is when it arrives.
class WallClockImages : public gf::Node {
 public:
  static gf::Contract describe() {
    gf::Contract c("bench source: bgr8 images stamped with the system clock");
    c.output<gf::Image>("image", "a grey image");
    c.param<std::int64_t>("count", 100, "images").at_least(0);
    c.param<std::int64_t>("width", 640, "pixels").range(1, 8192);
    c.param<std::int64_t>("height", 480, "pixels").range(1, 8192);
    c.param<double>("period_ms", 0.0, "pause between images; 0: as fast as the graph takes them").at_least(0);
    c.param<std::int64_t>("start_ns", 0, "when > 0: image i goes at this system-clock time + i x period_ms (a schedule "
                                         "another process can share)").at_least(0);
    return c;
  }
  void process(gf::NodeContext& ctx) override {
    const auto& p = ctx.params();
    if (ctx.invocation() >= p.get<std::int64_t>("count")) return ctx.close();
    const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(p.get<double>("period_ms") * 1e6));
    if (const auto start = p.get<std::int64_t>("start_ns"); start > 0)
      std::this_thread::sleep_until(std::chrono::system_clock::time_point(std::chrono::duration_cast<std::chrono::system_clock::duration>(
          std::chrono::nanoseconds(start) + period * ctx.invocation())));
    else if (period.count() > 0 && ctx.invocation() > 0)
      std::this_thread::sleep_for(period);
    if (mat_.empty()) mat_ = cv::Mat(p.get<int>("height"), p.get<int>("width"), CV_8UC3, cv::Scalar(90, 120, 150));
    ctx.set_timestamp(std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count());
    gf::Image img;
    img.mat = mat_;
    ctx.emit("image", std::move(img));
  }

 private:
  cv::Mat mat_;
};

class WallClockLatency : public gf::Node {
 public:
  static gf::Contract describe() {
    gf::Contract c("bench sink: records latency_ms (system clock now - the image's timestamp) and arrival_s");
    c.input<gf::Image>("image", "an image from wall_clock_images");
    c.param<std::string>("file", "", "when set: every frame's latency in ms, one per line, written at the end");
    return c;
  }
  void process(gf::NodeContext& ctx) override {
    const auto now = std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
    const double ms = static_cast<double>(now - ctx.timestamp()) * 1e-6;
    ctx.record("latency_ms", ms);
    ctx.record("arrival_s", static_cast<double>(now % 1000000000000LL) * 1e-9);
    latency_.push_back(ms);
  }
  void stop(gf::NodeContext& ctx) override {
    const auto file = ctx.params().get<std::string>("file");
    if (file.empty()) return;
    std::ofstream out(file);
    for (double ms : latency_) out << ms << "\n";
    if (!out) throw std::runtime_error("cannot write '" + file + "'");
  }

 private:
  std::vector<double> latency_;
};

}  // namespace

GRASPFLOW_PLUGIN("test_nodes", "1.0.0", GRASPFLOW_NODE(Counter, "counter"), GRASPFLOW_NODE(Passthrough, "passthrough"),
                 GRASPFLOW_NODE(Affine, "affine"), GRASPFLOW_NODE(Sum, "sum"), GRASPFLOW_NODE(Accumulate, "accumulate"),
                 GRASPFLOW_NODE(Record, "record"), GRASPFLOW_NODE(Fail, "fail"),
                 GRASPFLOW_NODE(Configurable, "configurable"), GRASPFLOW_NODE(ImageSource, "image_source"),
                 GRASPFLOW_NODE(ImageSink, "image_sink"), GRASPFLOW_NODE(WrongType, "wrong_type"),
                 GRASPFLOW_NODE(Maybe, "maybe"), GRASPFLOW_NODE(StoreUser, "store_user"), GRASPFLOW_NODE(Chatter, "chatter"),
                 GRASPFLOW_NODE(FrameProbe, "frame_probe"), GRASPFLOW_NODE(Rendezvous, "rendezvous"), GRASPFLOW_NODE(WallClockImages, "wall_clock_images"),
                 GRASPFLOW_NODE(WallClockLatency, "wall_clock_latency"),
                 GRASPFLOW_NODE(IntBridge<gf::BridgeRole::Send>, "test_send_int"),
                 GRASPFLOW_NODE(IntBridge<gf::BridgeRole::Receive>, "test_receive_int"), GRASPFLOW_RESOURCE(StoreResource, "store"),
                 GRASPFLOW_RESOURCE(OtherResource, "other"), GRASPFLOW_RESOURCE(MovingTransformResource, "moving_tf"))
