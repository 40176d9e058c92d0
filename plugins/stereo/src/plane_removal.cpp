#include "plane_removal.hpp"

#include <cmath>
#include <limits>
#include <pcl/ModelCoefficients.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/segmentation/sac_segmentation.h>

#include "segmentation.hpp"

namespace graspflow::stereo {

GroundPlane fit_ground_plane(const cv::Mat& disparity, const CameraModel& camera, double baseline_m, const PlaneParams& p) {
  GroundPlane g;
  if (disparity.type() != CV_32FC1) throw std::invalid_argument("disparity must be CV_32F");
  // On the stack, lent to PCL without ownership: a cloud from `new` here is deleted through a
  // shared_ptr inside PCL's library, where new and delete do not pair up (ASan: new vs free).
  pcl::PointCloud<pcl::PointXYZ> points;
  const pcl::PointCloud<pcl::PointXYZ>* cloud = &points;
  const double fb = camera.fx * baseline_m;
  for (int y = 0; y < disparity.rows; y += p.step)
    for (int x = 0; x < disparity.cols; x += p.step) {
      const float d = disparity.at<float>(y, x);
      if (!valid_disparity(d)) continue;
      const Eigen::Vector3d q = camera.unproject(x, y, fb / d);
      points.push_back(pcl::PointXYZ(float(q.x()), float(q.y()), float(q.z())));
    }
  if (cloud->size() < 3) {
    g.why = "fewer than 3 points with a disparity";
    return g;
  }
  pcl::SACSegmentation<pcl::PointXYZ> seg;
  seg.setOptimizeCoefficients(true);
  seg.setModelType(pcl::SACMODEL_PLANE);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setDistanceThreshold(p.distance);
  seg.setMaxIterations(p.max_iterations);
  seg.setInputCloud(pcl::PointCloud<pcl::PointXYZ>::ConstPtr(cloud, [](const pcl::PointCloud<pcl::PointXYZ>*) {}));
  pcl::PointIndices inliers;
  pcl::ModelCoefficients coefficients;
  seg.segment(inliers, coefficients);
  if (inliers.indices.empty() || coefficients.values.size() != 4) {
    g.why = "PCL's RANSAC found no plane";
    return g;
  }
  Eigen::Vector4d c(coefficients.values[0], coefficients.values[1], coefficients.values[2], coefficients.values[3]);
  c /= c.head<3>().norm();
  if (c[3] < 0) c = -c;  // the camera (origin) on the positive side: a x + b y + c z + d > 0 in front of it
  g.coefficients = c;
  g.support = double(inliers.indices.size()) / double(cloud->size());
  if (g.support < p.min_support) {
    g.why = "the best plane holds " + std::to_string(int(100 * g.support)) + "% of the points (min_support " +
            std::to_string(int(100 * p.min_support)) + "%)";
    return g;
  }
  g.found = true;
  return g;
}

cv::Mat remove_plane(const cv::Mat& disparity, const CameraModel& camera, double baseline_m, const GroundPlane& plane,
                     double distance) {
  cv::Mat out = disparity.clone();
  const double fb = camera.fx * baseline_m;
  for (int y = 0; y < out.rows; ++y) {
    float* row = out.ptr<float>(y);
    for (int x = 0; x < out.cols; ++x) {
      if (!valid_disparity(row[x])) {
        row[x] = std::numeric_limits<float>::quiet_NaN();
        continue;
      }
      const Eigen::Vector3d q = camera.unproject(x, y, fb / row[x]);
      const double s = plane.coefficients.head<3>().dot(q) + plane.coefficients[3];  // > 0: camera side
      if (s < distance) row[x] = std::numeric_limits<float>::quiet_NaN();
    }
  }
  return out;
}

}  // namespace graspflow::stereo
