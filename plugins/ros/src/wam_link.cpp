#include "wam_link.hpp"

#include <cstdlib>

namespace graspflow::rosnode::wam {

namespace {
std::string without_slash(std::string uri) {
  while (!uri.empty() && uri.back() == '/') uri.pop_back();
  return uri;
}
}  // namespace

std::shared_ptr<RosConnection> connect(const std::string& master_uri, double master_timeout_s) {
  try {
    if (master_uri.empty()) return RosConnection::acquire(master_timeout_s);
    // RosConnection reads the master from $ROS_MASTER_URI when it starts; point it at ours for
    // that moment only, so that the process's environment stays as it was.
    const char* before = std::getenv("ROS_MASTER_URI");
    const std::optional<std::string> saved = before ? std::optional<std::string>(before) : std::nullopt;
    setenv("ROS_MASTER_URI", master_uri.c_str(), 1);
    std::shared_ptr<RosConnection> c;
    try {
      c = RosConnection::acquire(master_timeout_s);
    } catch (...) {
      saved ? setenv("ROS_MASTER_URI", saved->c_str(), 1) : unsetenv("ROS_MASTER_URI");
      throw;
    }
    saved ? setenv("ROS_MASTER_URI", saved->c_str(), 1) : unsetenv("ROS_MASTER_URI");
    if (without_slash(c->master_uri()) != without_slash(master_uri))
      throw BackendError("this process talks to the ROS master " + c->master_uri() +
                         " already (roscpp has one master per process); master_uri " + master_uri + " cannot be used too");
    return c;
  } catch (const RosError& e) {
    throw BackendError(e.what());
  }
}

std::string join_name(const std::string& ns, const std::string& name) {
  std::string n = ns.empty() || ns.front() != '/' ? "/" + ns : ns;
  if (n.back() != '/') n += '/';
  return n + name;
}

double age_s(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

JointStateWatch::JointStateWatch(ros::NodeHandle& nh, const std::string& topic) : topic_(topic) {
  // Queue of 1: only the newest state matters; TCP_NODELAY, as wam_node sends small messages at
  // 250 Hz and Nagle's algorithm would bunch them.
  sub_ = nh.subscribe(topic, 1, &JointStateWatch::on_message, this, ros::TransportHints().tcpNoDelay());
}

JointStateWatch::~JointStateWatch() { sub_.shutdown(); }

void JointStateWatch::on_message(const sensor_msgs::JointState::ConstPtr& msg) {
  Sample s;
  s.name = msg->name;
  s.position = msg->position;
  s.velocity = msg->velocity;
  s.received = Clock::now();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    s.count = ++count_;
    previous_ = std::move(latest_);
    latest_ = std::move(s);
  }
  arrived_.notify_all();
}

std::optional<JointStateWatch::Sample> JointStateWatch::latest() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return latest_;
}

std::optional<JointStateWatch::Sample> JointStateWatch::previous() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return previous_;
}

std::optional<JointStateWatch::Sample> JointStateWatch::wait_after(std::uint64_t after, double timeout_s) const {
  std::unique_lock<std::mutex> lock(mutex_);
  if (!arrived_.wait_for(lock, std::chrono::duration<double>(timeout_s), [&] { return count_ > after; })) return std::nullopt;
  return latest_;
}

std::vector<int> index_of(const std::vector<std::string>& names, const std::vector<std::string>& want) {
  std::vector<int> out;
  for (const auto& w : want) {
    int found = -1;
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == w) found = static_cast<int>(i);
    if (found < 0) return {};
    out.push_back(found);
  }
  return out;
}

bool service_up(const std::string& service) { return ros::service::exists(service, false); }

}  // namespace graspflow::rosnode::wam
