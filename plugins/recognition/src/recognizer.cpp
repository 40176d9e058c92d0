#include "recognizer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

namespace graspflow::recognition {

Recognizer::Recognizer(ViewModel model, const RecognizerParams& params)
    : model_(std::move(model)), params_(params), matcher_(std::make_unique<ViewMatcher>(model_, params_.match)) {}

std::vector<Recognition> Recognizer::recognize(const Features& f) {
  std::vector<Recognition> out;
  if (f.keypoints.empty()) return out;
  const std::vector<Match> matches = matcher_->match(f.descriptors);
  std::vector<int> per_view(model_.views.size(), 0);
  for (const auto& m : matches) ++per_view[static_cast<std::size_t>(m.view)];
  const auto bins = hough_bins(matches, model_, f.keypoints, params_.hough);
  std::vector<char> used(f.keypoints.size(), 0);  // image features already explained by an accepted object
  while (static_cast<int>(out.size()) < params_.max_objects) {
    // Verify the largest bins; of the hypotheses that pass, take the one whose view fits best
    // (lowest e relative to its scale) among those with at least half the best inlier count:
    // a neighbouring view with many merged features can win a bin while a view closer to the
    // object's actual viewpoint explains the same features with less distortion.
    std::vector<Hypothesis> passed;
    int tried = 0;
    for (const auto& bin : bins) {
      if (tried >= params_.max_bins) break;
      std::vector<int> fresh;
      for (int i : bin)
        if (!used[static_cast<std::size_t>(matches[static_cast<std::size_t>(i)].image)]) fresh.push_back(i);
      if (static_cast<int>(fresh.size()) < params_.hough.min_votes) continue;
      ++tried;
      auto h = verify_bin(fresh, matches, model_, f.keypoints, params_.verify);
      if (!h) continue;
      if (params_.refine_affine)
        if (auto refined = refine_affine(*h, matches, model_, f.keypoints, params_.verify)) h = std::move(refined);
      std::vector<int> free_inliers;
      for (int i : h->inliers)
        if (!used[static_cast<std::size_t>(matches[static_cast<std::size_t>(i)].image)]) free_inliers.push_back(i);
      if (static_cast<int>(free_inliers.size()) < params_.verify.min_inliers) continue;
      if (h->error > params_.max_error_fraction * model_.training_max_dimension * h->transform.scale()) continue;
      passed.push_back(std::move(*h));
    }
    if (passed.empty()) break;
    std::size_t most = 0;
    for (const auto& h : passed) most = std::max(most, h.inliers.size());
    const Hypothesis* best = nullptr;
    for (const auto& h : passed)
      if (2 * h.inliers.size() >= most &&
          (!best || h.error / h.transform.scale() < best->error / best->transform.scale()))
        best = &h;
    out.push_back(describe(*best, matches, f, per_view));
    for (int i : best->inliers) used[static_cast<std::size_t>(matches[static_cast<std::size_t>(i)].image)] = 1;
  }
  return out;
}

Recognition Recognizer::describe(const Hypothesis& h, const std::vector<Match>& matches, const Features& f,
                                 const std::vector<int>& per_view) const {
  const ModelView& view = model_.views[static_cast<std::size_t>(h.view)];
  Recognition r;
  r.scale = h.transform.scale();
  r.angle_deg = h.transform.angle_deg();
  // [ToF-handover] §II.D: "each matched feature proposes an object center": the image location
  // minus the feature's offset from the centre, rotated and scaled into the image.
  const Similarity lin{h.transform.m, h.transform.n, 0, 0};
  auto offset_in_image = [&](cv::Point2d off) { return h.affine ? h.affine->apply_linear(off) : lin.apply(off); };
  auto to_image = [&](cv::Point2d p) { return h.affine ? h.affine->apply(p) : h.transform.apply(p); };
  std::vector<double> xs, ys;
  for (int i : h.inliers) {
    const Match& m = matches[static_cast<std::size_t>(i)];
    const ModelFeature& mf = view.features[static_cast<std::size_t>(m.model)];
    const cv::Point2d c = cv::Point2d(f.keypoints[static_cast<std::size_t>(m.image)].pt) - offset_in_image(mf.offset);
    r.proposed_centres.push_back(c);
    r.relative_depths.push_back(mf.depth);
    r.inlier_pixels.emplace_back(f.keypoints[static_cast<std::size_t>(m.image)].pt);
    xs.push_back(c.x);
    ys.push_back(c.y);
  }
  auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  r.centre = {median(xs), median(ys)};
  // The object's outline in the view, carried into the image by the fit (affine when refined).
  std::vector<cv::Point2f> outline;
  for (const auto& p : view.outline) outline.push_back(cv::Point2f(to_image(p)));
  r.box = cv::minAreaRect(outline);
  r.bounds = r.box.boundingRect2f() & cv::Rect2f(cv::boundingRect(outline));  // cv::boundingRect rounds outwards
  r.score = static_cast<double>(h.inliers.size()) / std::max(1, per_view[static_cast<std::size_t>(h.view)]);
  r.hypothesis = h;
  return r;
}

ObjectPose image_pose(const Recognition& r, const ViewModel& model) {
  ObjectPose o;
  o.id = model.name;
  o.size = model.object_size;
  o.confidence = r.score;
  o.pixel = r.centre;
  o.scale = r.scale;
  o.angle_deg = r.angle_deg;
  o.box = r.bounds;
  o.inliers = static_cast<int>(r.hypothesis.inliers.size());
  for (std::size_t i = 0; i < r.proposed_centres.size(); ++i)
    o.votes.push_back({r.proposed_centres[i],
                       i < r.relative_depths.size() ? r.relative_depths[i] : std::numeric_limits<double>::quiet_NaN(),
                       i < r.inlier_pixels.size() ? r.inlier_pixels[i] : cv::Point2d(-1, -1)});
  return o;
}

}  // namespace graspflow::recognition
