// ros_cloud and ros_joint_state, and the parameters every source shares (topic_stream.hpp).
//
// Example graph:
//   nodes:
//     cloud: {type: ros_cloud, params: {topic: /camera/depth/points, timeout_s: 5}}
//     arm:   {type: ros_joint_state, params: {joints: [shoulder_pan_joint, shoulder_lift_joint]}}
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/PointCloud2.h>

#include "ros_nodes.hpp"
#include "topic_stream.hpp"

namespace graspflow::rosnode {

void declare_master_timeout(Contract& c) {
  c.param<double>("master_timeout_s", 3.0,
                  "s: how long to wait for the ROS master (ROS_MASTER_URI) at start, and for any later master call")
      .range(0.1, 120);
}

void declare_source_params(Contract& c, const std::string& default_topic) {
  c.waits_for_data();  // process() waits for the next message: a worker of its own
  if (default_topic.empty()) c.required_param<std::string>("topic", "the topic to subscribe to");
  else c.param<std::string>("topic", default_topic, "the topic to subscribe to");
  c.param<std::int64_t>("queue_size", 2,
                        "messages kept while the graph is busy; when full the oldest is dropped (metric <node>.dropped)")
      .range(1, 10000);
  c.param<double>("timeout_s", 10.0,
                  "s without a message (before the first, or between two) after which the run fails naming the "
                  "topic; 0: wait forever")
      .at_least(0);
  c.param<double>("end_after_s", 0.0,
                  "s: once messages came, this long a silence ends the stream like a file's end (rosbag play); "
                  "0: never (timeout_s applies)")
      .at_least(0);
  declare_master_timeout(c);
}

SourceParams read_source_params(const Params& p) {
  SourceParams s;
  s.topic = p.get<std::string>("topic");
  s.queue_size = static_cast<std::size_t>(p.get<std::int64_t>("queue_size"));
  s.timeout_s = p.get<double>("timeout_s");
  s.end_after_s = p.get<double>("end_after_s");
  s.master_timeout_s = p.get<double>("master_timeout_s");
  return s;
}

namespace {

// A source of one topic whose message converts to one output packet.
template <class Msg, class Derived>
class SimpleSource : public Node {
 public:
  void start(NodeContext& ctx) override {
    const SourceParams p = read_source_params(ctx.params());
    conn_ = RosConnection::acquire(p.master_timeout_s);
    stream_.configure(conn_, p, "node '" + ctx.node_name() + "' (" + Derived::kType + ")");
    sub_ = stream_.subscribe();
    static_cast<Derived*>(this)->configure(ctx);
  }
  void process(NodeContext& ctx) override {
    Timestamp ts = 0;
    const auto it = stream_.next(ctx, ts);
    if (!it.msg) return ctx.close();
    ctx.set_timestamp(ts);
    stream_.record_drops(ctx);
    static_cast<Derived*>(this)->emit(ctx, *it.msg);
  }
  void stop(NodeContext&) override {
    sub_.shutdown();
    conn_.reset();
  }

 protected:
  std::shared_ptr<RosConnection> conn_;  // first: outlives the subscription
  TopicStream<Msg> stream_;
  ros::Subscriber sub_;
};

class CloudSource : public SimpleSource<sensor_msgs::PointCloud2, CloudSource> {
 public:
  static constexpr const char* kType = "ros_cloud";
  static Contract describe() {
    Contract c("sensor_msgs/PointCloud2 -> PointCloud: x y z (FLOAT32) and intensity (any numeric type; 0 when "
               "absent), organized clouds keep their layout, NaN points are kept; timestamp = header.stamp");
    c.primary_output<PointCloud>("cloud", "the cloud, frame_id = header.frame_id");
    declare_source_params(c, "");
    return c;
  }
  void configure(NodeContext&) {}
  void emit(NodeContext& ctx, const sensor_msgs::PointCloud2& msg) { ctx.emit("cloud", rosconv::cloud_from_msg(msg)); }
};

class JointStateSource : public SimpleSource<sensor_msgs::JointState, JointStateSource> {
 public:
  static constexpr const char* kType = "ros_joint_state";
  static Contract describe() {
    Contract c("sensor_msgs/JointState -> ArmState: q = position, qd = velocity (0 when the message has none), "
               "frame_id = header.frame_id; tcp, gripper and motion flags are not in the message and stay default");
    c.primary_output<ArmState>("arm", "the joint state");
    declare_source_params(c, "/joint_states");
    c.param<std::vector<std::string>>("joints", std::vector<std::string>{},
                                      "joint names to take, in this order (a message without one of them is an "
                                      "error); empty: every joint in the message's order");
    return c;
  }
  void configure(NodeContext& ctx) { joints_ = ctx.params().get<std::vector<std::string>>("joints"); }
  void emit(NodeContext& ctx, const sensor_msgs::JointState& msg) { ctx.emit("arm", rosconv::arm_from_joint_state(msg, joints_)); }

 private:
  std::vector<std::string> joints_;
};

}  // namespace

NodeType cloud_source_type() { return GRASPFLOW_NODE(CloudSource, "ros_cloud"); }
NodeType joint_state_source_type() { return GRASPFLOW_NODE(JointStateSource, "ros_joint_state"); }

}  // namespace graspflow::rosnode
