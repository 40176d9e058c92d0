// Run-time state of the scheduler, and the NodeContext a node sees during one invocation.
#pragma once

#include <spdlog/spdlog.h>

#include <atomic>
#include <boost/filesystem.hpp>
#include <chrono>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <memory>
#include <string>
#include <vector>

#include "graspflow/runtime.hpp"
#include "histogram.hpp"

namespace graspflow::detail {

// One frame in flight: created by a source invocation, held by every packet derived from it.
struct Ticket {
  explicit Ticket(std::shared_ptr<std::atomic<int>> c)
      : counter(std::move(c)), created(std::chrono::steady_clock::now()) {
    counter->fetch_add(1);
  }
  ~Ticket() { counter->fetch_sub(1); }
  Ticket(const Ticket&) = delete;
  Ticket& operator=(const Ticket&) = delete;
  std::shared_ptr<std::atomic<int>> counter;
  std::chrono::steady_clock::time_point created;
};
using Tickets = std::vector<std::shared_ptr<Ticket>>;

struct Entry {
  Packet packet;
  Tickets tickets;
};

struct EdgeRt {
  const EdgeModel* m = nullptr;
  std::string key;
  std::deque<Entry> q;
  EdgeStats stats;
  bool closed = false;  // the producer has finished
};

struct NodeRt;

// The resource objects of one run, indexed like GraphModel::resources.
struct ResourceTable {
  const GraphModel* graph = nullptr;
  std::vector<std::shared_ptr<void>> objects;
  // The run's transform tree: the graph's static frames with its tf sources attached once they
  // exist (so resources see only the static part while they are created).
  FrameTree frames;

  // `refs` maps the owner's parameters to resource indices (the loader checked them).
  std::shared_ptr<void> get(const std::map<std::string, int>& refs, const std::string& owner, std::string_view param,
                            TypeId type) const {
    auto it = refs.find(std::string(param));
    if (it == refs.end())
      throw ResourceError(owner + ": parameter '" + std::string(param) +
                          "' does not name a resource (declare it with Contract::resource<T>(), or it was left empty)");
    const ResourceModel& r = graph->resources[static_cast<std::size_t>(it->second)];
    if (r.provides != type)
      throw ResourceError(owner + ": resource '" + r.name + "' provides " + r.provides.name() + ", not " + type.name());
    const auto& object = objects[static_cast<std::size_t>(it->second)];
    if (!object) throw ResourceError(owner + ": resource '" + r.name + "' does not exist (yet or any more)");
    return object;
  }
};

// Repeated log lines: the first of a kind is printed, the same line (digits ignored) within the
// next few seconds only counted, and the count given with the next one printed or at the end of
// the run ("... (the last of 71 similar lines not shown)").
class LogLimiter {
 public:
  explicit LogLimiter(double window_s = 5.0) : window_(window_s) {}
  // True when the line should be printed now; `suffix` gets the count of lines held back since.
  bool admit(const std::string& owner, LogLevel level, const std::string& message, std::string& suffix);
  // The lines held back since each kind was last printed, for the end of the run.
  std::vector<std::pair<LogLevel, std::string>> pending();

 private:
  struct Kind {
    std::chrono::steady_clock::time_point last;
    std::int64_t held = 0;
    std::string owner, last_message;
    LogLevel level = LogLevel::Info;
  };
  double window_;
  std::mutex mu_;
  std::map<std::string, Kind> kinds_;
};

struct Task {
  NodeRt* node = nullptr;
  Timestamp ts = 0;
  std::vector<Packet> inputs;   // per input port
  std::vector<Packet> outputs;  // per output port, filled by emit()
  Tickets tickets;
  bool skip = false;  // a required input is empty: process() is not called
  bool kept = false;  // handed off to the worker that picked it, no other woken for it (hand_off_more)
  bool closed = false;
  std::string error;
  double latency_ns = 0;
  std::vector<std::pair<std::string, double>> metrics;
};

struct NodeRt {
  const NodeModel* m = nullptr;
  std::unique_ptr<Node> instance;
  std::vector<int> in_edge;                 // per input port: edge index, -1 unconnected
  std::vector<std::vector<int>> out_edges;  // per output port
  std::vector<const std::function<void(const Packet&)>*> observers;  // per output port (RunOptions::observe)
  std::vector<int> fwd_inputs, back_inputs;
  int primary = -1;
  bool source = false, sink = false;
  bool running = false, finished = false, started = false;
  std::int64_t invocations = 0, produced = 0, errors = 0, skipped = 0;
  int short_runs = 0;  // invocations in a row shorter than kShortTaskNs (scheduler.cpp: hand_off_more)
  std::shared_ptr<std::atomic<int>> in_flight = std::make_shared<std::atomic<int>>(0);
  std::vector<Packet> held;  // sync latest: last value per input
  bool fired_before = false;
  Timestamp last_ts = 0;
  std::vector<std::weak_ptr<Ticket>> last_tickets;
  Histogram latency;
};

// Synchronisation policies (scheduler_sync.cpp): true when `n` can fire, with its inputs in `task`.
bool take_exact(NodeRt& n, std::vector<EdgeRt>& edges, Task& task);
bool take_nearest(NodeRt& n, std::vector<EdgeRt>& edges, Task& task);
bool take_latest(NodeRt& n, std::vector<EdgeRt>& edges, Task& task);
void pop_into(EdgeRt& e, Task& task, int port);
void drop_front(EdgeRt& e);  // counted as dropped

class TaskContext final : public NodeContext {
 public:
  // `metrics` collects what start()/stop() record (no task then).
  using LogSink = std::function<void(const std::string&, LogLevel, const std::string&)>;
  TaskContext(const GraphModel& g, NodeRt& n, Task* task, const std::atomic<bool>& stopping, const ResourceTable& resources,
              const LogSink* log_sink, LogLimiter* limiter, std::vector<std::pair<std::string, double>>* metrics = nullptr)
      : g_(g), n_(n), task_(task), stopping_(stopping), resources_(resources), log_sink_(log_sink), limiter_(limiter),
        lifecycle_metrics_(metrics) {
    if (task_) {
      ts_ = task_->ts;
      task_->outputs.assign(n_.out_edges.size(), Packet());
    }
  }

  const std::string& node_name() const override { return n_.m->name; }
  const std::string& graph_name() const override { return g_.name; }
  const Params& params() const override { return n_.m->params; }
  const FrameTree& frames() const override { return resources_.frames; }
  bool has_resource(std::string_view param) const override { return n_.m->resource_refs.count(std::string(param)) != 0; }
  std::string resolve_path(const std::string& path) const override {
    boost::filesystem::path p(path);
    if (p.is_absolute() || path.empty()) return path;
    return (boost::filesystem::path(n_.m->base_dir) / p).lexically_normal().string();
  }
  Timestamp timestamp() const override { return ts_; }
  void set_timestamp(Timestamp ts) override {
    if (!n_.source) throw std::logic_error("node '" + n_.m->name + "': only sources set timestamps");
    ts_ = ts;
  }
  std::int64_t invocation() const override { return n_.invocations; }

  const Packet& input(std::string_view port) const override {
    const auto& ins = n_.m->contract().inputs();
    for (std::size_t i = 0; i < ins.size(); ++i)
      if (ins[i].name == port) return task_ ? task_->inputs[i] : empty_;
    throw std::invalid_argument("node '" + n_.m->name + "' (type '" + n_.m->type + "') has no input '" +
                                std::string(port) + "'");
  }

  void emit(std::string_view port, Packet packet) override {
    if (!task_) throw std::logic_error("node '" + n_.m->name + "': emit() is only allowed in process()");
    const auto& outs = n_.m->contract().outputs();
    for (std::size_t i = 0; i < outs.size(); ++i) {
      if (outs[i].name != port) continue;
      if (packet.empty()) return;
      if (outs[i].type != packet.type() && outs[i].type != TypeId::of<AnyType>())
        throw PacketTypeError("node '" + n_.m->name + "': output '" + outs[i].name + "' is declared " +
                              outs[i].type.name() + " but got a packet of " + packet.type().name());
      if (!task_->outputs[i].empty())
        throw std::logic_error("node '" + n_.m->name + "': output '" + outs[i].name +
                               "' emitted twice in one invocation");
      task_->outputs[i] = std::move(packet);
      return;
    }
    throw std::invalid_argument("node '" + n_.m->name + "' (type '" + n_.m->type + "') has no output '" +
                                std::string(port) + "'");
  }

  void close() override {
    if (!n_.source) throw std::logic_error("node '" + n_.m->name + "': only sources close");
    closed_ = true;
  }
  bool closed() const { return closed_; }
  bool stop_requested() const override { return stopping_.load(std::memory_order_relaxed); }
  void end_run() override {
    if (end_run_) end_run_->store(true);
  }
  void set_end_run(std::atomic<bool>* flag) { end_run_ = flag; }

  void record(std::string_view metric, double value) override {
    if (task_) task_->metrics.emplace_back(std::string(metric), value);
    else if (lifecycle_metrics_) lifecycle_metrics_->emplace_back(std::string(metric), value);
  }
  void log(LogLevel level, std::string_view message) override {
    log_line(n_.m->name, level, std::string(message), log_sink_, limiter_);
  }

  // Shared with the resources' context: to the program's sink if it has one, else to the console
  // through the limiter.
  static void log_line(const std::string& owner, LogLevel level, const std::string& message, const LogSink* sink,
                       LogLimiter* limiter) {
    if (sink && *sink) {
      static std::mutex mu;  // log sinks need not be thread-safe
      std::lock_guard<std::mutex> lock(mu);
      (*sink)(owner, level, message);
      return;
    }
    const auto lvl = level == LogLevel::Debug  ? spdlog::level::debug
                     : level == LogLevel::Info ? spdlog::level::info
                     : level == LogLevel::Warn ? spdlog::level::warn
                                               : spdlog::level::err;
    if (!spdlog::should_log(lvl)) return;
    std::string suffix;
    // Debug lines are asked for (SPDLOG_LEVEL=debug) to follow every step: never held back.
    if (limiter && level != LogLevel::Debug && !limiter->admit(owner, level, message, suffix)) return;
    spdlog::log(lvl, "[{}] {}{}", owner, message, suffix);
  }

 protected:
  std::shared_ptr<void> resource_object(std::string_view param, TypeId type) const override {
    return resources_.get(n_.m->resource_refs, "node '" + n_.m->name + "'", param, type);
  }

 public:

 private:
  const GraphModel& g_;
  NodeRt& n_;
  Task* task_;
  const std::atomic<bool>& stopping_;
  std::atomic<bool>* end_run_ = nullptr;  // set for process(): the scheduler's end-of-run request
  const ResourceTable& resources_;
  const LogSink* log_sink_;
  LogLimiter* limiter_;
  std::vector<std::pair<std::string, double>>* lifecycle_metrics_;
  Timestamp ts_ = 0;
  bool closed_ = false;
  Packet empty_;
};

// scheduler_resources.cpp. On failure `error` names the graph, resource, type and location, and
// whatever was created is destroyed again.
bool create_resources(const GraphModel& g, ResourceTable& table, const TaskContext::LogSink* sink, LogLimiter* limiter,
                      std::string& error);
void destroy_resources(ResourceTable& table);

}  // namespace graspflow::detail
