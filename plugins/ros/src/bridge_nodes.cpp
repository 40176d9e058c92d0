#include "bridge.hpp"

namespace graspflow::ros_bridge {

void declare_common(Contract& c, BridgeRole role) {
  c.bridge(role, "ros");
  c.param<std::string>("topic", "", "the ROS topic (the loader names it /graspflow/GRAPH/NODE/PORT)");
  c.param<std::int64_t>("queue", 4, "the edge's depth: block = messages in flight unacknowledged at most, latest = newest kept")
      .range(1, 100000);
  c.param<std::string>("policy", "block", "the edge's policy: block (back-pressure across processes) or latest (drop oldest)")
      .one_of({"block", "latest"});
  c.param<double>("master_timeout_s", 5.0, "how long the ROS master may take to answer").range(0.1, 600);
  if (role == BridgeRole::Send) {
    c.param<std::int64_t>("subscribers", 1, "receiving processes to wait for before the first message (the loader counts them)")
        .at_least(0);
    c.param<double>("connect_timeout_s", 60.0, "how long to wait for them; 0: forever").at_least(0);
  } else {
    c.param<double>("timeout_s", 60.0, "how long to wait for a sender to appear; 0: forever").at_least(0);
    c.param<double>("lost_after_s", 1.0, "a sender gone this long before its end of stream ends this part").range(0.05, 600);
  }
}

std::vector<NodeType> bridge_types() {
  std::vector<NodeType> out;
  for_each_travelling_type([&](auto kind, const std::string& name) {
    using T = typename decltype(kind)::type;
    out.push_back(GRASPFLOW_NODE(Send<T>, "ros_send_" + name));
    out.push_back(GRASPFLOW_NODE(Receive<T>, "ros_receive_" + name));
  });
  return out;
}

}  // namespace graspflow::ros_bridge
