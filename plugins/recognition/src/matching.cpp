#include "matching.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

namespace graspflow::recognition {

ViewMatcher::ViewMatcher(const ViewModel& model, const MatchParams& params) : model_(model), params_(params) {
  index_.resize(model.views.size());
  for (std::size_t v = 0; v < model.views.size(); ++v) rebuild(v);
}

void ViewMatcher::rebuild(std::size_t v) {
  if (index_.size() < model_.views.size()) index_.resize(model_.views.size());
  index_[v] = std::make_unique<cv::flann::Index>(model_.views[v].descriptors, cv::flann::KDTreeIndexParams(params_.trees),
                                                 cvflann::FLANN_DIST_L2);
}

std::vector<Match> ViewMatcher::match(const cv::Mat& descriptors, bool all) {
  std::vector<Match> out;
  if (descriptors.empty()) return out;
  CV_Assert(descriptors.type() == CV_32F && descriptors.cols == model_.views.front().descriptors.cols);
  for (std::size_t v = 0; v < model_.views.size(); ++v) {
    const ModelView& view = model_.views[v];
    const int k = std::min<int>(4, view.descriptors.rows);
    cv::Mat idx, dist;
    index_[v]->knnSearch(descriptors, idx, dist, k, cv::flann::SearchParams(params_.checks));
    for (int i = 0; i < descriptors.rows; ++i) {
      const int best = idx.at<int>(i, 0);
      if (best < 0) continue;
      const cv::Point2f p = view.features[static_cast<std::size_t>(best)].pt;
      const float tol = std::max(3.f, 0.5f * view.features[static_cast<std::size_t>(best)].size);
      // The second neighbour must be a different feature: merged training images leave copies
      // of one physical feature at (almost) the same place in a view (Lowe 2004 §7.1 compares
      // against the closest neighbour "that comes from a different object" for the same reason).
      float d2 = std::numeric_limits<float>::infinity();
      for (int j = 1; j < k; ++j) {
        const int o = idx.at<int>(i, j);
        if (o < 0) continue;
        if (cv::norm(view.features[static_cast<std::size_t>(o)].pt - p) > tol) {
          d2 = std::sqrt(dist.at<float>(i, j));  // FLANN's L2 returns squared distances
          break;
        }
      }
      const float d1 = std::sqrt(dist.at<float>(i, 0));
      if (all || d1 < params_.ratio * d2) out.push_back({static_cast<int>(v), best, i, d1, d2});
    }
  }
  return out;
}

namespace {

// The two bins nearest to continuous coordinate q (bin b covers [b, b+1)).
std::array<int, 2> two_nearest(double q) {
  const int b = static_cast<int>(std::floor(q));
  return {b, q - b >= 0.5 ? b + 1 : b - 1};
}

double wrap360(double a) {
  a = std::fmod(a, 360.0);
  return a < 0 ? a + 360.0 : a;
}

}  // namespace

std::vector<std::vector<int>> hough_bins(const std::vector<Match>& matches, const ViewModel& model,
                                         const std::vector<cv::KeyPoint>& keypoints, const HoughParams& p) {
  const int n_orient = std::max(1, static_cast<int>(std::lround(360.0 / p.orientation_bin_deg)));
  const double log_factor = std::log(p.scale_bin_factor);
  std::map<std::array<int, 5>, std::vector<int>> bins;
  for (std::size_t i = 0; i < matches.size(); ++i) {
    const Match& m = matches[i];
    const ModelView& view = model.views[static_cast<std::size_t>(m.view)];
    const ModelFeature& f = view.features[static_cast<std::size_t>(m.model)];
    const cv::KeyPoint& k = keypoints[static_cast<std::size_t>(m.image)];
    const double dtheta = wrap360(k.angle - f.angle);
    const double ds = k.size / f.size;
    // The object centre this match predicts: the image point minus the feature's offset from
    // the centre, rotated and scaled by the match's own orientation and scale change.
    const double c = std::cos(dtheta * CV_PI / 180), s = std::sin(dtheta * CV_PI / 180);
    const cv::Point2d off = f.offset;
    const cv::Point2d centre(k.pt.x - ds * (c * off.x - s * off.y), k.pt.y - ds * (s * off.x + c * off.y));
    const auto ob = two_nearest(dtheta / p.orientation_bin_deg);
    const auto sb = two_nearest(std::log(ds) / log_factor);
    for (int ks : sb) {
      // Location bins are 0.25 x the model dimension as projected at this scale bin (Lowe 2004:
      // "the maximum projected training image dimension (using the predicted scale)").
      const double w = p.location_bin_fraction * view.max_dimension() * std::pow(p.scale_bin_factor, ks + 0.5);
      const auto xb = two_nearest(centre.x / w), yb = two_nearest(centre.y / w);
      for (int ko : ob)
        for (int kx : xb)
          for (int ky : yb) bins[{m.view, ((ko % n_orient) + n_orient) % n_orient, ks, kx, ky}].push_back(static_cast<int>(i));
    }
  }
  std::vector<std::vector<int>> out;
  for (auto& [key, members] : bins)
    if (static_cast<int>(members.size()) >= p.min_votes) out.push_back(std::move(members));
  // Largest first; equal sizes keep the map's (deterministic) order.
  std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.size() > b.size(); });
  return out;
}

std::optional<Hypothesis> verify_bin(const std::vector<int>& bin, const std::vector<Match>& matches,
                                     const ViewModel& model, const std::vector<cv::KeyPoint>& keypoints,
                                     const VerifyParams& p) {
  if (bin.empty()) return std::nullopt;
  const int view = matches[static_cast<std::size_t>(bin.front())].view;
  const ModelView& mv = model.views[static_cast<std::size_t>(view)];
  const std::size_t min_inliers = static_cast<std::size_t>(std::max(3, p.min_inliers));
  auto model_pt = [&](int i) { return cv::Point2d(mv.features[static_cast<std::size_t>(matches[static_cast<std::size_t>(i)].model)].pt); };
  auto image_pt = [&](int i) { return cv::Point2d(keypoints[static_cast<std::size_t>(matches[static_cast<std::size_t>(i)].image)].pt); };
  auto fit = [&](const std::vector<int>& set) {
    std::vector<cv::Point2d> a, b;
    for (int i : set) {
      a.push_back(model_pt(i));
      b.push_back(image_pt(i));
    }
    return fit_similarity(a, b);
  };
  std::optional<Similarity> t;
  double clip = std::numeric_limits<double>::infinity();
  auto residual_ok = [&](int i) {
    const double r = cv::norm(t->apply(model_pt(i)) - image_pt(i));
    return r < p.outlier_fraction * mv.max_dimension() * t->scale() && r <= clip;
  };
  auto error_of = [&](const std::vector<int>& set) {
    std::vector<cv::Point2d> a, b;
    for (int i : set) {
      a.push_back(model_pt(i));
      b.push_back(image_pt(i));
    }
    return similarity_error(*t, a, b);
  };
  // Re-fit without the outliers until the set is stable.
  auto remove_outliers = [&](std::vector<int> set) -> std::optional<std::vector<int>> {
    for (int iter = 0; iter < 20; ++iter) {
      if (set.size() < min_inliers || !(t = fit(set)) || !(t->scale() > 1e-9)) return std::nullopt;
      if (p.sigma_clip > 0) clip = std::max(1.0, p.sigma_clip * error_of(set));
      std::vector<int> keep;
      for (int i : set)
        if (residual_ok(i)) keep.push_back(i);
      if (keep.size() == set.size()) return set;
      set = std::move(keep);
    }
    return set;
  };
  if (!p.remove_outliers) {
    if (bin.size() < min_inliers || !(t = fit(bin))) return std::nullopt;
    std::vector<cv::Point2d> a, b;
    for (int i : bin) {
      a.push_back(model_pt(i));
      b.push_back(image_pt(i));
    }
    Hypothesis h{view, *t, bin, similarity_error(*t, a, b), static_cast<int>(bin.size()), std::nullopt};
    return h;
  }
  auto found = remove_outliers(bin);
  if (!found) return std::nullopt;
  std::vector<int> set = std::move(*found);
  if (p.grow) {
    // Top-down matching: every match of this view that agrees with the transform joins (a match
    // may have voted into another bin only because of its own noisy scale or orientation).
    std::vector<int> all;
    for (std::size_t i = 0; i < matches.size(); ++i)
      if (matches[i].view == view && residual_ok(static_cast<int>(i))) all.push_back(static_cast<int>(i));
    if (auto again = remove_outliers(std::move(all))) set = std::move(*again);
  }
  if (set.size() < min_inliers || !(t = fit(set))) return std::nullopt;
  Hypothesis h;
  h.view = view;
  h.transform = *t;
  h.inliers = set;
  h.votes = static_cast<int>(bin.size());
  std::vector<cv::Point2d> a, b;
  for (int i : set) {
    a.push_back(model_pt(i));
    b.push_back(image_pt(i));
  }
  h.error = similarity_error(*t, a, b);
  return h;
}

std::optional<Hypothesis> refine_affine(const Hypothesis& h, const std::vector<Match>& matches, const ViewModel& model,
                                        const std::vector<cv::KeyPoint>& keypoints, const VerifyParams& p) {
  const ModelView& mv = model.views[static_cast<std::size_t>(h.view)];
  const std::size_t min_inliers = static_cast<std::size_t>(std::max(4, p.min_inliers));
  auto model_pt = [&](int i) { return cv::Point2d(mv.features[static_cast<std::size_t>(matches[static_cast<std::size_t>(i)].model)].pt); };
  auto image_pt = [&](int i) { return cv::Point2d(keypoints[static_cast<std::size_t>(matches[static_cast<std::size_t>(i)].image)].pt); };
  auto fit = [&](const std::vector<int>& set, double* error) {
    std::vector<cv::Point2d> a, b;
    for (int i : set) {
      a.push_back(model_pt(i));
      b.push_back(image_pt(i));
    }
    auto t = fit_affine(a, b);
    if (t && error) *error = affine_error(*t, a, b);
    return t;
  };
  std::vector<int> set = h.inliers;
  std::optional<Affine> t;
  for (int iter = 0; iter < 20; ++iter) {
    if (set.size() < min_inliers || !(t = fit(set, nullptr))) return std::nullopt;
    const double scale = std::sqrt(std::abs(t->a * t->d - t->b * t->c));
    if (!(scale > 1e-9)) return std::nullopt;
    const double tol = p.outlier_fraction * mv.max_dimension() * scale;
    std::vector<int> next;
    for (std::size_t i = 0; i < matches.size(); ++i)
      if (matches[i].view == h.view && cv::norm(t->apply(model_pt(static_cast<int>(i))) - image_pt(static_cast<int>(i))) < tol)
        next.push_back(static_cast<int>(i));
    if (next == set) break;
    set = std::move(next);
  }
  Hypothesis r = h;
  double error = 0;
  if (set.size() < min_inliers || !(t = fit(set, &error))) return std::nullopt;
  r.affine = *t;
  r.transform = t->nearest_similarity();
  r.inliers = std::move(set);
  r.error = error;
  return r;
}

}  // namespace graspflow::recognition
