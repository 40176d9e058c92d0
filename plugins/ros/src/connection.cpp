#include "connection.hpp"

#include <fcntl.h>
#include <netdb.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <ros/master.h>
#include <ros/names.h>
#include <ros/ros.h>
#include <ros/spinner.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <mutex>

// ros::init reads the master URI once per process and keeps it; roscpp's own init.cpp sets it
// through this function, which libroscpp exports but no header declares. Calling it again before
// ros::start() points the next connection at the master ROS_MASTER_URI names now.
namespace ros::master {
void init(const M_string& remappings);
}

namespace graspflow::rosnode {

namespace {

std::mutex g_mutex;
std::weak_ptr<RosConnection> g_current;

std::string env_or(const char* name, const std::string& fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::string(v) : fallback;
}

// A TCP connect to the master with a deadline: roscpp's own XML-RPC client would wait for the
// kernel's connect timeout (minutes) on a host that drops packets.
std::string probe(const std::string& host, int port, double timeout_s) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* found = nullptr;
  const std::string port_s = std::to_string(port);
  if (const int rc = getaddrinfo(host.c_str(), port_s.c_str(), &hints, &found); rc != 0)
    return "cannot resolve host '" + host + "': " + gai_strerror(rc);
  std::string why = "no address";
  for (addrinfo* a = found; a; a = a->ai_next) {
    const int s = socket(a->ai_family, a->ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC, a->ai_protocol);
    if (s < 0) continue;
    int rc = connect(s, a->ai_addr, a->ai_addrlen);
    if (rc != 0 && errno == EINPROGRESS) {
      pollfd p{s, POLLOUT, 0};
      rc = poll(&p, 1, static_cast<int>(std::lround(timeout_s * 1000)));
      if (rc == 0) {
        why = "no answer within " + std::to_string(timeout_s).substr(0, 4) + " s";
        close(s);
        continue;
      }
      int err = 0;
      socklen_t len = sizeof err;
      getsockopt(s, SOL_SOCKET, SO_ERROR, &err, &len);
      rc = err == 0 ? 0 : -1;
      errno = err;
    }
    if (rc == 0) {
      close(s);
      freeaddrinfo(found);
      return "";
    }
    why = std::strerror(errno);
    close(s);
  }
  freeaddrinfo(found);
  return why;
}

}  // namespace

std::pair<std::string, int> parse_master_uri(const std::string& uri) {
  const std::string scheme = "http://";
  if (uri.compare(0, scheme.size(), scheme) != 0) throw RosError("ROS_MASTER_URI '" + uri + "' is not an http://HOST:PORT/ URI");
  const std::string rest = uri.substr(scheme.size());
  const auto colon = rest.rfind(':');
  if (colon == std::string::npos || colon == 0) throw RosError("ROS_MASTER_URI '" + uri + "' has no port (http://HOST:PORT/)");
  const std::string host = rest.substr(0, colon);
  const std::string port_s = rest.substr(colon + 1, rest.find('/', colon) - colon - 1);
  char* end = nullptr;
  const long port = std::strtol(port_s.c_str(), &end, 10);
  if (port_s.empty() || *end != '\0' || port <= 0 || port > 65535) throw RosError("ROS_MASTER_URI '" + uri + "': bad port '" + port_s + "'");
  return {host, static_cast<int>(port)};
}

std::shared_ptr<RosConnection> RosConnection::acquire(double master_timeout_s) {
  std::lock_guard<std::mutex> lock(g_mutex);
  if (auto current = g_current.lock()) return current;

  std::shared_ptr<RosConnection> c(new RosConnection());
  if (ros::isStarted()) {
    // The program runs roscpp itself: share its connection, leave its lifetime to it.
    c->uri_ = ros::master::getURI();
    c->nh_ = std::make_unique<ros::NodeHandle>();
    g_current = c;
    return c;
  }
  c->uri_ = env_or("ROS_MASTER_URI", "http://localhost:11311/");
  const auto [host, port] = parse_master_uri(c->uri_);
  const std::string hint = "; start a master there (roscore) or point ROS_MASTER_URI at the one that runs";
  if (const std::string why = probe(host, port, master_timeout_s); !why.empty())
    throw RosError("ROS master " + c->uri_ + " (ROS_MASTER_URI) is not reachable: " + why + hint);

  const ros::M_string remap{{"__master", c->uri_}};
  if (!ros::isInitialized()) {
    ros::init(remap, env_or("GRASPFLOW_ROS_NODE_NAME", "graspflow"),
              ros::init_options::NoSigintHandler | ros::init_options::AnonymousName);
  } else {
    ros::master::init(remap);
  }
  // Every later master call (advertise, subscribe, getTopics) gives up after this long.
  ros::master::setRetryTimeout(ros::WallDuration(master_timeout_s));
  if (!ros::master::check())
    throw RosError("ROS master " + c->uri_ + " (ROS_MASTER_URI) accepts connections but does not answer as a ROS master" + hint);
  ros::start();
  c->owns_ = true;
  c->spinner_ = std::make_unique<ros::AsyncSpinner>(2);
  c->spinner_->start();
  c->nh_ = std::make_unique<ros::NodeHandle>();
  g_current = c;
  return c;
}

RosConnection::~RosConnection() {
  nh_.reset();
  if (spinner_) spinner_->stop();
  spinner_.reset();
  if (owns_) ros::shutdown();
}

std::optional<std::string> RosConnection::published_type(const std::string& topic) const {
  const std::string name = ros::names::resolve(topic);
  ros::master::V_TopicInfo topics;
  if (!ros::master::getTopics(topics)) return std::nullopt;
  for (const auto& t : topics)
    if (t.name == name) return t.datatype;
  return std::nullopt;
}

void RosConnection::check_type(const std::string& topic, const std::string& expected, const std::string& who) const {
  const auto type = published_type(topic);
  if (type && *type != expected && *type != "*")
    throw RosError("topic '" + ros::names::resolve(topic) + "' is published as '" + *type + "', " + who + " expects '" + expected + "'");
}

}  // namespace graspflow::rosnode
