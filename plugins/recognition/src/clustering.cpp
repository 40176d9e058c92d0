#include "clustering.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace graspflow::recognition {

const char* to_string(ClusterCase c) {
  switch (c) {
    case ClusterCase::NewCluster: return "new cluster";
    case ClusterCase::NewLinkedView: return "new linked view";
    case ClusterCase::Merged: return "merged";
  }
  return "?";
}

std::optional<float> centre_depth(const cv::Mat& depth, const cv::Mat& mask) {
  if (depth.empty()) return std::nullopt;
  std::vector<float> v;
  for (int y = 0; y < depth.rows; ++y)
    for (int x = 0; x < depth.cols; ++x) {
      const float d = depth.at<float>(y, x);
      if (std::isfinite(d) && d > 0 && (mask.empty() || mask.at<uchar>(y, x))) v.push_back(d);
    }
  if (v.empty()) return std::nullopt;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

namespace {

// Depth of a feature relative to the centre ([ToF-handover] §II.D), NaN where unknown.
float relative_depth(const cv::Mat& depth, std::optional<float> centre, cv::Point2f p) {
  if (depth.empty() || !centre) return std::numeric_limits<float>::quiet_NaN();
  const int x = cvRound(p.x), y = cvRound(p.y);
  if (x < 0 || y < 0 || x >= depth.cols || y >= depth.rows) return std::numeric_limits<float>::quiet_NaN();
  const float d = depth.at<float>(y, x);
  return std::isfinite(d) && d > 0 ? d - *centre : std::numeric_limits<float>::quiet_NaN();
}

}  // namespace

ViewClusterer::ViewClusterer(const features::SiftParams& sift, const ClusterParams& params, std::string name,
                             Eigen::Vector3d object_size)
    : sift_(sift), params_(params) {
  model_.name = std::move(name);
  model_.object_size = object_size;
  model_.threshold_fraction = params.threshold_fraction;
  matcher_ = std::make_unique<ViewMatcher>(model_, params_.match);
}

ViewClusterer::~ViewClusterer() = default;

TrainingStep ViewClusterer::add(const TrainingImage& img) {
  CV_Assert(img.grey.type() == CV_8UC1);
  cv::Point2f centre(img.grey.cols / 2.f, img.grey.rows / 2.f);
  cv::Rect2f extent(0, 0, static_cast<float>(img.grey.cols), static_cast<float>(img.grey.rows));
  if (!img.mask.empty()) {
    CV_Assert(img.mask.type() == CV_8UC1 && img.mask.size() == img.grey.size());
    // The object's centre is the centroid of its mask (m10/m00, m01/m00), its extent the mask's box.
    const cv::Moments m = cv::moments(img.mask, true);
    if (m.m00 <= 0) throw std::invalid_argument("training image '" + img.name + "': its mask is empty");
    centre = cv::Point2f(static_cast<float>(m.m10 / m.m00), static_cast<float>(m.m01 / m.m00));
    extent = cv::boundingRect(img.mask);
  }
  if (img.centre) centre = *img.centre;
  if (!img.depth.empty()) CV_Assert(img.depth.type() == CV_32FC1 && img.depth.size() == img.grey.size());
  return add(sift_.detect(img.grey, {}, img.mask), img.name, centre, extent, img.depth, img.mask, img.centre_depth);
}

TrainingStep ViewClusterer::found_view(const Features& f, const std::string& name, cv::Point2f centre,
                                       cv::Rect2f extent, const cv::Mat& depth, const cv::Mat& mask,
                                       std::optional<float> dc, TrainingStep step) {
  ModelView v;
  v.id = static_cast<int>(model_.views.size());
  v.centre = centre;
  v.extent = extent;
  v.images.push_back(name);
  if (!mask.empty()) {
    std::vector<cv::Point> nz;
    cv::findNonZero(mask, nz);
    std::vector<cv::Point> hull;
    cv::convexHull(nz, hull);
    for (const auto& p : hull) v.outline.emplace_back(static_cast<float>(p.x), static_cast<float>(p.y));
  }
  if (v.outline.size() < 3)
    v.outline = {extent.tl(), {extent.x + extent.width, extent.y}, extent.br(), {extent.x, extent.y + extent.height}};
  for (const auto& k : f.keypoints)
    v.features.push_back({k.pt, k.size, k.angle, k.pt - centre, relative_depth(depth, dc, k.pt)});
  v.descriptors = f.descriptors.clone();
  if (step.kind == ClusterCase::NewLinkedView) {
    v.links.push_back(step.matched_view);
    model_.views[static_cast<std::size_t>(step.matched_view)].links.push_back(v.id);
  }
  model_.views.push_back(std::move(v));
  matcher_->rebuild(model_.views.size() - 1);
  step.view = model_.views.back().id;
  step.added = static_cast<int>(f.keypoints.size());
  return step;
}

TrainingStep ViewClusterer::add(const Features& f, const std::string& name, cv::Point2f centre, cv::Rect2f extent,
                                const cv::Mat& depth, const cv::Mat& mask, std::optional<float> known_centre_depth) {
  if (f.keypoints.empty()) throw std::invalid_argument("training image '" + name + "' has no SIFT features");
  model_.training_max_dimension =
      std::max<double>(model_.training_max_dimension, std::max(f.image_size.width, f.image_size.height));
  TrainingStep step;
  step.threshold = model_.threshold();
  step.features = static_cast<int>(f.keypoints.size());
  const std::optional<float> dc = known_centre_depth && !depth.empty() ? known_centre_depth : centre_depth(depth, mask);
  if (model_.views.empty()) return found_view(f, name, centre, extent, depth, mask, dc, step);

  // Match to every existing view; per view keep the verified hypothesis with the most inliers.
  const std::vector<Match> all = matcher_->match(f.descriptors, true);
  // Geometry is judged at each matched feature's root (its first observation in the view), see
  // ModelFeature::root.
  std::vector<Match> passed;
  for (const auto& m : all)
    if (m.d1 < params_.match.ratio * m.d2) {
      Match r = m;
      const auto& feats = model_.views[static_cast<std::size_t>(m.view)].features;
      const int root = feats[static_cast<std::size_t>(m.model)].root;
      if (root >= 0) r.model = root;
      if (params_.measure_from_founding_image && feats[static_cast<std::size_t>(r.model)].source != 0) continue;
      passed.push_back(r);
    }
  std::vector<std::optional<Hypothesis>> best(model_.views.size());
  std::vector<int> judged(model_.views.size(), 0);
  int tried = 0;
  for (const auto& bin : hough_bins(passed, model_, f.keypoints, params_.hough)) {
    const auto v = static_cast<std::size_t>(passed[static_cast<std::size_t>(bin.front())].view);
    if (judged[v] >= params_.bins_per_view) continue;
    if (tried++ >= params_.max_bins) break;
    ++judged[v];
    auto h = verify_bin(bin, passed, model_, f.keypoints, params_.verify);
    // Within a view, a bin that allows merging wins over a larger one that does not.
    auto& b = best[v];
    if (h && (!b || (h->error <= step.threshold && b->error > step.threshold))) b = std::move(h);
  }
  // Prefer a view the image can merge into (e <= T); otherwise the best-matching one.
  const Hypothesis* chosen = nullptr;
  for (const auto& h : best)
    if (h && (!chosen || (h->error <= step.threshold) > (chosen->error <= step.threshold) ||
              ((h->error <= step.threshold) == (chosen->error <= step.threshold) && h->inliers.size() > chosen->inliers.size())))
      chosen = &*h;
  if (!chosen) return found_view(f, name, centre, extent, depth, mask, dc, step);  // case 3
  step.matched_view = chosen->view;
  step.error = chosen->error;
  step.inliers = static_cast<int>(chosen->inliers.size());
  step.transform = chosen->transform;
  if (chosen->error > step.threshold) {  // case 1
    step.kind = ClusterCase::NewLinkedView;
    return found_view(f, name, centre, extent, depth, mask, dc, step);
  }
  // Case 2: transform every feature of the image into the view (u = A x + t, so x = A^-1 (u - t)).
  step.kind = ClusterCase::Merged;
  step.view = chosen->view;
  ModelView& view = model_.views[static_cast<std::size_t>(chosen->view)];
  const Similarity& t = chosen->transform;
  std::vector<char> duplicate(f.keypoints.size(), 0);
  std::vector<int> root(f.keypoints.size(), -1);
  for (int i : chosen->inliers) {
    const Match& m = passed[static_cast<std::size_t>(i)];
    if (m.d1 < params_.duplicate_ratio * m.d2) duplicate[static_cast<std::size_t>(m.image)] = 1;
    root[static_cast<std::size_t>(m.image)] = m.model;  // already a root (see above)
  }
  std::vector<int> rows;
  const int source = static_cast<int>(view.images.size());
  // Offsets are taken from this image's own object centre, carried into the view: for a 3D
  // object the centre does not move with the similarity, so a feature proposes the centre as it
  // was seen from the viewpoint the feature was observed from ([ToF-handover] §II.D).
  const cv::Point2f own_centre(t.invert(centre));
  for (std::size_t i = 0; i < f.keypoints.size(); ++i) {
    if (duplicate[i]) continue;
    const cv::KeyPoint& k = f.keypoints[i];
    const cv::Point2f p = cv::Point2f(t.invert(k.pt));
    float angle = static_cast<float>(std::fmod(k.angle - t.angle_deg() + 720.0, 360.0));
    view.features.push_back({p, static_cast<float>(k.size / t.scale()), angle, p - own_centre,
                             relative_depth(depth, dc, k.pt), root[i], source});
    rows.push_back(static_cast<int>(i));
  }
  for (int r : rows) view.descriptors.push_back(f.descriptors.row(r));
  view.images.push_back(name);
  matcher_->rebuild(static_cast<std::size_t>(chosen->view));
  step.added = static_cast<int>(rows.size());
  return step;
}

}  // namespace graspflow::recognition
