// ros_image with depth_topic: an RGB-D driver's colour and registered depth (iai_kinect2's
// kinect2_bridge: image_color_rect + image_depth_rect + camera_info with one stamp), played from
// a bag written by rosbag's own Python API, come out of one node as image + depth pairs.
#include <cstdio>
#include <fstream>

#include "graspflow/types/image.hpp"
#include "ros_fixture.hpp"

namespace graspflow::rostest {
namespace {

// Three frames at t = 5, 5.1, 5.2 s; the second has no depth (a dropped message): its image goes
// alone. Depth 16UC1: 750 mm everywhere but pixel (2, 1) = 0 (no reading).
const char* kWriter = R"PY(
import sys, rosbag, rospy
from sensor_msgs.msg import Image, CameraInfo
bag = rosbag.Bag(sys.argv[1], 'w')
for i in range(3):
    t = rospy.Time(5, i * 100000000)
    img = Image(width=4, height=3, encoding='bgr8', step=12, data=bytes([10 * i] * 36))
    img.header.stamp = t
    img.header.frame_id = 'kinect2_rgb_optical_frame'
    info = CameraInfo(width=4, height=3, K=[500, 0, 2, 0, 500, 1.5, 0, 0, 1], D=[0.0] * 5, distortion_model='plumb_bob')
    info.header.stamp = t
    bag.write('/kinect2/qhd/camera_info', info, t)
    bag.write('/kinect2/qhd/image_color_rect', img, t)
    if i != 1:
        px = [750] * 12
        px[1 * 4 + 2] = 0
        data = b''.join(v.to_bytes(2, 'little') for v in px)
        d = Image(width=4, height=3, encoding='16UC1', step=8, data=data)
        d.header.stamp = t
        bag.write('/kinect2/qhd/image_depth_rect', d, t)
bag.close()
)PY";

TEST_F(RosTest, ColourAndRegisteredDepthComeAsPairs) {
  const std::string script = ::testing::TempDir() + "graspflow_rgbd_bag.py", bag = ::testing::TempDir() + "graspflow_rgbd.bag";
  std::ofstream(script) << kWriter;
  // Debian's rosbag Python module belongs to /usr/bin/python3.
  ASSERT_EQ(std::system(("/usr/bin/python3 " + script + " " + bag).c_str()), 0);
  RosPeer& play = peer({"rosbag", "play", "-q", "--wait-for-subscribers", "-r", "2", bag});
  auto r = runner("ros_image");
  r.params("{topic: /kinect2/qhd/image_color_rect, depth_topic: /kinect2/qhd/image_depth_rect, end_after_s: 1.5}");
  const auto result = r.run();
  ASSERT_TRUE(result.ok) << result.error << "\n" << play.output();
  ASSERT_EQ(r.outputs("image").size(), 3u) << play.output();
  ASSERT_EQ(r.outputs("depth").size(), 2u);
  EXPECT_EQ(r.outputs("depth")[0].timestamp(), 5000000000LL);
  EXPECT_EQ(r.outputs("depth")[1].timestamp(), 5200000000LL);
  const auto& d = r.outputs("depth")[1].get<DepthImage>();
  EXPECT_FLOAT_EQ(d.depth.at<float>(0, 0), 0.75f);
  EXPECT_TRUE(std::isnan(d.depth.at<float>(1, 2)));
  ASSERT_TRUE(d.camera.has_value());
  EXPECT_DOUBLE_EQ(d.camera->fx, 500);
  EXPECT_EQ(r.outputs("image")[2].get<Image>().mat.at<cv::Vec3b>(0, 0)[0], 20);
  EXPECT_EQ(result.report.metrics.at("unpaired_images").count, 1);
}

}  // namespace
}  // namespace graspflow::rostest
