// sim_view_stats: a sink that turns what a sim sensor saw into run-report metrics, so a cell can
// be checked from `graspflow run ... --stats` without a viewer.
#include <cmath>

#include "graspflow/types/image.hpp"
#include "graspflow/types/point_cloud.hpp"
#include "nodes.hpp"

namespace graspflow::sim {

Contract ViewStats::describe() {
  Contract c("Records per-frame metrics of a sim view: objects in view, visible fraction, valid depth / points");
  c.input<GroundTruth>("ground_truth", "ground truth of the view");
  c.optional_input<DepthImage>("depth", "depth image (valid_depth_fraction)");
  c.optional_input<PointCloud>("cloud", "point cloud (valid_point_fraction)");
  c.param<std::string>("prefix", "", "prepended to the metric names");
  c.param<double>("min_visible", 0.5, "visible fraction from which an object counts as in view").range(0, 1);
  return c;
}

void ViewStats::process(NodeContext& ctx) {
  const std::string prefix = ctx.params().get<std::string>("prefix");
  const double min_visible = ctx.params().get<double>("min_visible");
  const auto& gt = ctx.in<GroundTruth>("ground_truth");
  int in_view = 0;
  double fraction = 0;
  for (const auto& o : gt.objects) {
    in_view += o.visible_fraction >= min_visible;
    fraction += o.visible_fraction;
  }
  ctx.record(prefix + "objects_in_view", in_view);
  if (!gt.objects.empty()) ctx.record(prefix + "mean_visible_fraction", fraction / double(gt.objects.size()));
  if (ctx.has("depth")) {
    const cv::Mat& d = ctx.in<DepthImage>("depth").depth;
    ctx.record(prefix + "valid_depth_fraction", double(cv::countNonZero(d == d)) / double(d.total()));
  }
  if (ctx.has("cloud")) {
    const auto& cloud = ctx.in<PointCloud>("cloud").cloud;
    std::size_t valid = 0;
    for (const auto& p : cloud.points) valid += std::isfinite(p.z);
    ctx.record(prefix + "valid_point_fraction", cloud.empty() ? 0.0 : double(valid) / double(cloud.size()));
  }
}

}  // namespace graspflow::sim
