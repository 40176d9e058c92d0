// json_writer: what a graph found, one JSON object per frame and line, for a robot program that
// tails the file.
//
// Example graph:
//   log: {type: json_writer, params: {path: out/results.jsonl}}
//   edges:
//     - locate.objects -> log.objects
//     - grasp.targets -> log.targets
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "graspflow/types/detections.hpp"
#include "graspflow/types/grasp_targets.hpp"
#include "graspflow/types/object_poses.hpp"
#include "io_files.hpp"
#include "io_nodes.hpp"
#include "json_types.hpp"

namespace graspflow::io {
namespace {

class JsonWriter : public Node {
 public:
  static Contract describe() {
    Contract c("Writes one JSON object per frame as a line (JSON Lines): the timestamp and every connected input "
               "that has a value (see the plugin README for the format)");
    c.optional_input<ObjectPoses>("objects", "recognised objects");
    c.optional_input<Detections>("detections", "2D detections");
    c.optional_input<GraspTargets>("targets", "grasp targets");
    c.optional_input<ArmState>("arm", "the arm's state");
    c.param<std::string>("path", "results.jsonl", "file to write, relative to the working directory; its folder is "
                                                  "created");
    c.param<bool>("append", false, "add to an existing file instead of replacing it");
    c.param<bool>("skip_empty", false, "write no line for a frame where no input has a value");
    c.param<bool>("fsync", false, "fsync after every line (survives a power cut; slower)");
    return c;
  }

  void start(NodeContext& ctx) override {
    const auto& p = ctx.params();
    path_ = p.get<std::string>("path");
    if (path_.empty()) throw std::invalid_argument("parameter 'path' is empty");
    skip_empty_ = p.get<bool>("skip_empty");
    fsync_ = p.get<bool>("fsync");
    make_parent_dirs(path_);
    // O_APPEND: every line goes to the end in one write(), so a reader tailing the file sees
    // whole lines only, and a second writer cannot interleave inside one.
    const int flags = O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC | (p.get<bool>("append") ? 0 : O_TRUNC);
    fd_ = ::open(path_.c_str(), flags, 0644);
    if (fd_ < 0) throw std::runtime_error("cannot open '" + path_ + "' for writing: " + std::strerror(errno));
  }

  void process(NodeContext& ctx) override {
    nlohmann::json line = {{"timestamp_ns", ctx.timestamp()}, {"node", ctx.node_name()}, {"frame", frame_++}};
    bool any = false;
    auto add = [&](const char* port, auto&& convert) {
      if (!ctx.has(port)) return;
      line[port] = convert();
      any = true;
    };
    add("objects", [&] { return objects_json(ctx.in<ObjectPoses>("objects")); });
    add("detections", [&] { return detections_json(ctx.in<Detections>("detections")); });
    add("targets", [&] { return targets_json(ctx.in<GraspTargets>("targets")); });
    add("arm", [&] { return arm_json(ctx.in<ArmState>("arm")); });
    if (!any && skip_empty_) return;
    const std::string text = line.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
    std::size_t done = 0;
    while (done < text.size()) {
      const ssize_t n = ::write(fd_, text.data() + done, text.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) throw std::runtime_error("cannot write to '" + path_ + "': " + std::strerror(errno));
      done += static_cast<std::size_t>(n);
    }
    if (fsync_ && ::fsync(fd_) != 0) throw std::runtime_error("cannot fsync '" + path_ + "': " + std::strerror(errno));
  }

  void stop(NodeContext&) override {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }
  ~JsonWriter() override {
    if (fd_ >= 0) ::close(fd_);
  }

 private:
  std::string path_;
  int fd_ = -1;
  bool skip_empty_ = false, fsync_ = false;
  std::int64_t frame_ = 0;
};

}  // namespace

NodeType json_writer_type() { return GRASPFLOW_NODE(JsonWriter, "json_writer"); }

}  // namespace graspflow::io
