#include "ground_truth.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>

namespace graspflow::sim {

namespace {

// The 8 corners of an object's bounding box in the world frame.
std::vector<Eigen::Vector3d> box_corners(const SimObject& obj, const Eigen::Isometry3d& world_T_body) {
  std::vector<Eigen::Vector3d> out;
  const Eigen::Vector3d h = 0.5 * obj.size;
  for (int c = 0; c < 8; ++c)
    out.push_back(world_T_body * (obj.center + Eigen::Vector3d(c & 1 ? h.x() : -h.x(), c & 2 ? h.y() : -h.y(),
                                                                c & 4 ? h.z() : -h.z())));
  return out;
}

}  // namespace

std::vector<int> objects_in_view(const World& world, const mjData* data, const Eigen::Isometry3d& world_T_sensor,
                                 const CameraModel& camera) {
  std::vector<int> out;
  const Eigen::Isometry3d sensor_T_world = world_T_sensor.inverse();
  const auto& objects = world.objects();
  for (std::size_t i = 0; i < objects.size(); ++i) {
    double u0 = 1e9, v0 = 1e9, u1 = -1e9, v1 = -1e9;
    bool in_front = false;
    for (const auto& p : box_corners(objects[i], world.body_pose(data, objects[i].body))) {
      const Eigen::Vector3d q = sensor_T_world * p;
      if (q.z() <= 0) continue;
      in_front = true;
      const auto uv = camera.project(q);
      u0 = std::min(u0, uv->x()), u1 = std::max(u1, uv->x());
      v0 = std::min(v0, uv->y()), v1 = std::max(v1, uv->y());
    }
    if (in_front && u1 >= -0.5 && v1 >= -0.5 && u0 <= camera.width - 0.5 && v0 <= camera.height - 0.5)
      out.push_back(int(i));
  }
  return out;
}

GroundTruth compute_ground_truth(const GroundTruthInput& in) {
  GroundTruth gt;
  gt.sensor_frame = in.sensor_frame;
  gt.world_T_sensor = in.world_T_sensor;
  const World& world = *in.world;
  const auto& objects = world.objects();
  const auto& geom_object = world.geom_object();
  const Eigen::Isometry3d sensor_T_world = in.world_T_sensor.inverse();

  // One pass over the segmentation: which object owns each pixel.
  std::vector<cv::Mat> masks(objects.size());
  std::vector<int> pixels(objects.size(), 0);
  if (!in.segment.empty()) {
    for (int y = 0; y < in.segment.rows; ++y) {
      const int* s = in.segment.ptr<int>(y);
      for (int x = 0; x < in.segment.cols; ++x) {
        if (s[x] < 0 || s[x] >= int(geom_object.size())) continue;
        const int o = geom_object[std::size_t(s[x])];
        if (o < 0) continue;
        if (masks[std::size_t(o)].empty()) masks[std::size_t(o)] = cv::Mat::zeros(in.segment.size(), CV_8U);
        masks[std::size_t(o)].at<unsigned char>(y, x) = 255;
        ++pixels[std::size_t(o)];
      }
    }
  }

  for (std::size_t i = 0; i < objects.size(); ++i) {
    const SimObject& obj = objects[i];
    GroundTruthObject g;
    g.id = obj.id;
    g.pose_world = world.body_pose(in.data, obj.body);
    g.pose_sensor = sensor_T_world * g.pose_world;
    g.size = obj.size;
    if (!masks[i].empty()) {
      g.mask = masks[i];
      std::vector<cv::Point> points;
      cv::findNonZero(masks[i], points);
      g.box = cv::boundingRect(points);
      g.obb = cv::minAreaRect(points);
    } else {
      g.mask = cv::Mat::zeros(in.segment.empty() ? cv::Size(in.camera.width, in.camera.height) : in.segment.size(), CV_8U);
    }
    // In-plane angle: direction in the image of the object's x axis through its box centre.
    const Eigen::Vector3d c = g.pose_sensor * obj.center;
    const Eigen::Vector3d a = g.pose_sensor * (obj.center + Eigen::Vector3d(std::max(obj.size.x(), 0.01), 0, 0));
    const auto pc = in.camera.project(c), pa = in.camera.project(a);
    if (pc && pa) g.angle_deg = std::atan2(pa->y() - pc->y(), pa->x() - pc->x()) * 180.0 / M_PI;
    if (in.unoccluded && i < in.unoccluded->size() && (*in.unoccluded)[i] > 0)
      g.visible_fraction = std::min(1.0, double(pixels[i]) / double((*in.unoccluded)[i]));
    gt.objects.push_back(std::move(g));
  }
  return gt;
}

}  // namespace graspflow::sim
