// Point clouds (PCL). Organized clouds keep the sensor's row/column layout (width x height).
#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <string>

namespace graspflow {

struct PointCloud {
  // x, y, z in metres in `frame_id`; intensity carries the sensor's amplitude where it has one
  // (ToF), 0 otherwise. Invalid points are NaN.
  pcl::PointCloud<pcl::PointXYZI> cloud;
  std::string frame_id;
};

}  // namespace graspflow
