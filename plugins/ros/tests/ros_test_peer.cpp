// A roscpp peer for the ros plugin's tests, where rostopic is too slow (a burst of messages) or
// cannot be used (graspflow_msgs has no Python module). Run by the tests as a separate process,
// since roscpp allows one node per process and the plugin under test is that node there.
//
//   ros_test_peer echo-detections TOPIC     prints the first graspflow_msgs/Detections, exits
//   ros_test_peer pub-images TOPIC N        waits for a subscriber, publishes N mono8 images
//                                           stamped 1..N s at once, exits
//   ros_test_peer pub-joints TOPIC N        waits for a subscriber, publishes N joint states
//                                           stamped 10, 11, ... s, 10 ms apart, exits
//   ros_test_peer pub-tf                    /tf_static world -> base (x 1 m, latched), then, once
//                                           someone listens, /tf base -> tool with x = t - 100 s
//                                           for t = 100.00 .. 101.00 s; runs until stopped
#include <geometry_msgs/TransformStamped.h>
#include <graspflow_msgs/Detections.h>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <tf2_msgs/TFMessage.h>

#include <cstdio>
#include <string>

namespace {

bool wait_subscriber(const ros::Publisher& pub, double seconds) {
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(seconds);
  while (pub.getNumSubscribers() == 0 && ros::WallTime::now() < end && ros::ok()) ros::WallDuration(0.005).sleep();
  return pub.getNumSubscribers() > 0;
}

int echo_detections(ros::NodeHandle& nh, const std::string& topic) {
  bool done = false;
  auto sub = nh.subscribe<graspflow_msgs::Detections>(topic, 4, [&](const graspflow_msgs::Detections::ConstPtr& m) {
    std::printf("header %u %u %s %u %u\n", m->header.stamp.sec, m->header.stamp.nsec, m->header.frame_id.c_str(), m->image_width,
                m->image_height);
    for (const auto& d : m->items)
      std::printf("item %d %s %.6f %.6f %.6f %.6f %.6f %.6f %.6f %.6f %.6f %.6f\n", d.class_id, d.label.c_str(), d.score, d.x, d.y,
                  d.width, d.height, d.rotated_cx, d.rotated_cy, d.rotated_width, d.rotated_height, d.rotated_angle);
    std::fflush(stdout);
    done = true;
  });
  std::printf("subscribed\n");
  std::fflush(stdout);
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(20);
  while (!done && ros::ok() && ros::WallTime::now() < end) ros::spinOnce(), ros::WallDuration(0.005).sleep();
  return done ? 0 : 2;
}

int pub_images(ros::NodeHandle& nh, const std::string& topic, int n) {
  auto pub = nh.advertise<sensor_msgs::Image>(topic, static_cast<std::uint32_t>(n));
  if (!wait_subscriber(pub, 20)) return 2;
  for (int i = 1; i <= n; ++i) {
    sensor_msgs::Image m;
    m.header.stamp = ros::Time(i, 0);
    m.header.frame_id = "burst";
    m.encoding = "mono8";
    m.width = m.height = 4;
    m.step = 4;
    m.data.assign(16, static_cast<std::uint8_t>(i));
    pub.publish(m);
  }
  ros::WallDuration(1.0).sleep();  // let the queue drain before the connection goes
  return 0;
}

int pub_joints(ros::NodeHandle& nh, const std::string& topic, int n) {
  auto pub = nh.advertise<sensor_msgs::JointState>(topic, static_cast<std::uint32_t>(n));
  if (!wait_subscriber(pub, 20)) return 2;
  for (int i = 0; i < n; ++i) {
    sensor_msgs::JointState js;
    js.header.stamp = ros::Time(10 + i, 0);
    js.name = {"a", "b"};
    js.position = {0.1 * i, -0.1 * i};
    pub.publish(js);
    ros::WallDuration(0.01).sleep();
  }
  ros::WallDuration(0.5).sleep();
  return 0;
}

geometry_msgs::TransformStamped transform(const std::string& parent, const std::string& child, double x, ros::Time t) {
  geometry_msgs::TransformStamped tf;
  tf.header.stamp = t;
  tf.header.frame_id = parent;
  tf.child_frame_id = child;
  tf.transform.translation.x = x;
  tf.transform.rotation.w = 1;
  return tf;
}

int pub_tf(ros::NodeHandle& nh) {
  auto stat = nh.advertise<tf2_msgs::TFMessage>("/tf_static", 1, true);
  tf2_msgs::TFMessage s;
  s.transforms.push_back(transform("world", "base", 1.0, ros::Time(1, 0)));
  stat.publish(s);
  auto dyn = nh.advertise<tf2_msgs::TFMessage>("/tf", 10);
  if (!wait_subscriber(dyn, 20)) return 2;
  // One message with the whole history: a burst of 101 would overflow tf2's subscriber queue.
  tf2_msgs::TFMessage d;
  for (int i = 0; i <= 100; ++i) d.transforms.push_back(transform("base", "tool", 0.01 * i, ros::Time(100, 0) + ros::Duration(0.01 * i)));
  dyn.publish(d);
  std::printf("published\n");
  std::fflush(stdout);
  while (ros::ok()) ros::WallDuration(0.05).sleep();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "";
  ros::init(argc, argv, "graspflow_test_peer", ros::init_options::AnonymousName);
  ros::NodeHandle nh;
  if (mode == "echo-detections" && argc == 3) return echo_detections(nh, argv[2]);
  ros::AsyncSpinner spinner(1);
  spinner.start();
  if (mode == "pub-images" && argc == 4) return pub_images(nh, argv[2], std::stoi(argv[3]));
  if (mode == "pub-joints" && argc == 4) return pub_joints(nh, argv[2], std::stoi(argv[3]));
  if (mode == "pub-tf") return pub_tf(nh);
  std::fprintf(stderr, "usage: ros_test_peer echo-detections TOPIC | pub-images TOPIC N | pub-joints TOPIC N | pub-tf\n");
  return 1;
}
