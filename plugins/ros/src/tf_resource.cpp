// ros_tf: the robot's tf tree (/tf and /tf_static) as a graph's changing frames.
//
//   resources:
//     tf: {type: ros_tf, params: {cache_s: 10}}
//   frames:
//     - {tf: tf}
//     - {parent: tool0, child: kinect_optical, file: hand_eye.yml}
//
// Nodes then look transforms up at their packet's timestamp (ns -> ros::Time); a static transform
// of the graph hangs off a frame of the tf tree (FrameTree::attach).
#include <tf2/exceptions.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "graspflow/frames.hpp"
#include "ros_nodes.hpp"
#include "topic_stream.hpp"

namespace graspflow::rosnode {
namespace {

// tf2 frame ids never start with '/', but old bags and tf (version 1) users write them so.
std::string frame_name(const std::string& f) { return !f.empty() && f.front() == '/' ? f.substr(1) : f; }

class RosTransforms : public TransformSource {
 public:
  RosTransforms(std::shared_ptr<RosConnection> conn, double cache_s, double lookup_timeout_s)
      : conn_(std::move(conn)), buffer_(ros::Duration(cache_s)), timeout_(lookup_timeout_s) {
    listener_ = std::make_unique<tf2_ros::TransformListener>(buffer_, conn_->handle());
  }
  ~RosTransforms() override { listener_.reset(); }

  std::optional<Eigen::Isometry3d> find(const std::string& target, const std::string& source, std::int64_t at) const override {
    ros::Time when(0);  // tf2: the newest transform known
    if (at != kLatest) {
      if (at < 0) return std::nullopt;
      try {
        when = rosconv::to_ros_time(at);
      } catch (const rosconv::ConvertError&) {
        return std::nullopt;
      }
    }
    geometry_msgs::TransformStamped t;
    try {
      t = buffer_.lookupTransform(frame_name(target), frame_name(source), when, ros::Duration(timeout_));
    } catch (const tf2::TransformException&) {
      return std::nullopt;
    }
    const auto& q = t.transform.rotation;
    const auto& v = t.transform.translation;
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::Quaterniond(q.w, q.x, q.y, q.z).normalized().toRotationMatrix();
    T.translation() = Eigen::Vector3d(v.x, v.y, v.z);
    return T;
  }

  std::vector<std::string> frames() const override {
    std::vector<std::string> out;
    buffer_._getFrameStrings(out);
    return out;
  }

 private:
  std::shared_ptr<RosConnection> conn_;  // first: outlives the listener
  tf2_ros::Buffer buffer_;
  double timeout_;
  std::unique_ptr<tf2_ros::TransformListener> listener_;
};

struct TfResource {
  static Contract describe() {
    Contract c("The tf tree of the ROS system (/tf, /tf_static) as changing frames: name it in the graph's frames as "
               "`- {tf: NAME}`; lookups at the packet's timestamp, nothing (an error of the node that asked) when tf "
               "cannot answer");
    c.provides<TransformSource>();
    c.param<double>("cache_s", 10.0, "s of transform history kept (lookups further back fail)").range(0.1, 3600);
    c.param<double>("lookup_timeout_s", 0.0,
                    "s a lookup may wait for a transform that has not arrived yet (a frame stamped just now); 0: "
                    "answer from what is there")
        .range(0, 60);
    declare_master_timeout(c);
    return c;
  }
  static std::shared_ptr<TransformSource> create(ResourceContext& ctx) {
    const auto& p = ctx.params();
    return std::make_shared<RosTransforms>(RosConnection::acquire(p.get<double>("master_timeout_s")), p.get<double>("cache_s"),
                                           p.get<double>("lookup_timeout_s"));
  }
};

}  // namespace

ResourceType tf_resource_type() { return GRASPFLOW_RESOURCE(TfResource, "ros_tf"); }

}  // namespace graspflow::rosnode
