// Resources of a run (created before any node starts, destroyed after every node stopped) and
// the limiter for repeated log lines.
#include <cctype>

#include "scheduler_context.hpp"

namespace graspflow::detail {

namespace {

class ResourceCtx final : public ResourceContext {
 public:
  ResourceCtx(const GraphModel& g, const ResourceModel& r, const ResourceTable& table, const TaskContext::LogSink* sink,
              LogLimiter* limiter)
      : g_(g), r_(r), table_(table), sink_(sink), limiter_(limiter) {}
  const std::string& resource_name() const override { return r_.name; }
  const std::string& graph_name() const override { return g_.name; }
  const Params& params() const override { return r_.params; }
  const FrameTree& frames() const override { return table_.frames; }
  void log(LogLevel level, std::string_view message) override {
    TaskContext::log_line(r_.name, level, std::string(message), sink_, limiter_);
  }
  bool has_resource(std::string_view param) const override { return r_.resource_refs.count(std::string(param)) != 0; }

 protected:
  std::shared_ptr<void> resource_object(std::string_view param, TypeId type) const override {
    return table_.get(r_.resource_refs, "resource '" + r_.name + "'", param, type);
  }

 private:
  const GraphModel& g_;
  const ResourceModel& r_;
  const ResourceTable& table_;
  const TaskContext::LogSink* sink_;
  LogLimiter* limiter_;
};

// "FILE:LINE:COL: graph 'g': resource 'r' (type 't')".
std::string where(const GraphModel& g, const ResourceModel& r) {
  const std::string at =
      r.loc.line > 0 ? r.loc.file + ":" + std::to_string(r.loc.line) + ":" + std::to_string(r.loc.col) + ": " : "";
  return at + "graph '" + g.name + "': resource '" + r.name + "' (type '" + r.type + "')";
}

// "target at t=1200000000 ns is 3.5 s old" and "... t=1300000000 ns is 3.6 s old" are one kind.
std::string kind_of(const std::string& owner, LogLevel level, const std::string& message) {
  std::string key = owner + '\x1f' + std::to_string(static_cast<int>(level)) + '\x1f';
  for (std::size_t i = 0; i < message.size(); ++i) {
    if (std::isdigit(static_cast<unsigned char>(message[i]))) {
      key += '#';
      while (i + 1 < message.size() && (std::isdigit(static_cast<unsigned char>(message[i + 1])) || message[i + 1] == '.')) ++i;
    } else {
      key += message[i];
    }
  }
  return key;
}

}  // namespace

bool create_resources(const GraphModel& g, ResourceTable& table, const TaskContext::LogSink* sink, LogLimiter* limiter,
                      std::string& error) {
  table.graph = &g;
  table.frames = g.frames;
  table.objects.assign(g.resources.size(), nullptr);
  for (std::size_t i = 0; i < g.resources.size(); ++i) {
    const ResourceModel& r = g.resources[i];
    if (r.given.object) {
      table.objects[i] = r.given.object;
      continue;
    }
    try {
      ResourceCtx ctx(g, r, table, sink, limiter);
      ResourceObject made = r.entry->type->create(ctx);
      if (!made.object) throw std::runtime_error("its factory returned nothing");
      if (made.type != r.provides)
        throw std::runtime_error("its factory made a " + made.type.name() + " but its contract provides " + r.provides.name());
      table.objects[i] = std::move(made.object);
    } catch (const std::exception& e) {
      error = where(g, r) + " cannot be created: " + e.what();
      destroy_resources(table);
      return false;
    }
  }
  for (int i : g.tf_sources)
    table.frames.attach(std::static_pointer_cast<const TransformSource>(table.objects[static_cast<std::size_t>(i)]));
  return true;
}

void destroy_resources(ResourceTable& table) {
  table.frames = table.graph ? table.graph->frames : FrameTree();
  // Reverse creation order: a resource goes before those it named.
  for (auto it = table.objects.rbegin(); it != table.objects.rend(); ++it) it->reset();
}

bool LogLimiter::admit(const std::string& owner, LogLevel level, const std::string& message, std::string& suffix) {
  const auto now = std::chrono::steady_clock::now();
  std::lock_guard<std::mutex> lock(mu_);
  Kind& k = kinds_[kind_of(owner, level, message)];
  const bool first = k.owner.empty();
  if (!first && std::chrono::duration<double>(now - k.last).count() < window_) {
    ++k.held;
    k.last_message = message;
    return false;
  }
  if (k.held > 0) suffix = " (after " + std::to_string(k.held) + " similar lines not shown)";
  k.held = 0;
  k.last = now;
  k.owner = owner;
  k.level = level;
  return true;
}

std::vector<std::pair<LogLevel, std::string>> LogLimiter::pending() {
  std::lock_guard<std::mutex> lock(mu_);
  std::vector<std::pair<LogLevel, std::string>> out;
  for (auto& [key, k] : kinds_) {
    if (k.held == 0) continue;
    out.emplace_back(k.level, "[" + k.owner + "] " + k.last_message + " (the last of " + std::to_string(k.held) +
                                  " similar lines not shown)");
    k.held = 0;
  }
  return out;
}

}  // namespace graspflow::detail
