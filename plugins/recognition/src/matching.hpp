// Matching image features to model views, Hough clustering of the matches and least-squares
// verification: the steps [ToF-handover] §II.B applies both when training (to decide how a training
// image joins the model) and when recognising.
#pragma once

#include <opencv2/flann.hpp>
#include <memory>
#include <optional>
#include <vector>

#include "model.hpp"
#include "similarity.hpp"

namespace graspflow::recognition {

// A nearest-neighbour match of image feature `image` to feature `model` of view `view`.
struct Match {
  int view = 0, model = 0, image = 0;
  float d1 = 0, d2 = 0;  // distance to the nearest and to the second-nearest distinct model feature
};

struct MatchParams {
  double ratio = 0.8;  // Lowe's ratio test: keep d1 < ratio * d2
  int trees = 4;       // FLANN randomised kd-trees
  int checks = 64;     // leaves FLANN visits per query
};

// One FLANN kd-tree index per model view. Matching per view (not against all views at once)
// keeps the ratio test meaningful: the same physical feature lives in several views, and its
// copy in a neighbouring view must not count as a "second-closest" competitor.
class ViewMatcher {
 public:
  ViewMatcher(const ViewModel& model, const MatchParams& params);
  // Nearest model feature of each image descriptor in every view. With `all`, every image
  // feature's nearest neighbour is returned (the trainer needs d1/d2 for all); otherwise only
  // those passing the ratio test.
  std::vector<Match> match(const cv::Mat& descriptors, bool all = false);
  // Rebuilds the index of view `v` after it changed (training).
  void rebuild(std::size_t v);

 private:
  const ViewModel& model_;
  MatchParams params_;
  std::vector<std::unique_ptr<cv::flann::Index>> index_;
};

// Hough bins ([ToF-handover] §II.B): each match votes for the object's orientation, scale and
// location.
struct HoughParams {
  double orientation_bin_deg = 30;     // "a bin size of 30 degrees for orientation"
  double scale_bin_factor = 2;         // "a factor of 2 for scale"
  double location_bin_fraction = 0.25; // "0.25 times the maximum model dimension for location"
  int min_votes = 3;                   // "only bins with at least 3 entries are considered"
};

// Bins with at least min_votes matches, as lists of indices into `matches`, largest first. Every
// match votes into the 2 nearest bins of each of the 4 dimensions (16 bins, Lowe 2004 §7.3).
std::vector<std::vector<int>> hough_bins(const std::vector<Match>& matches, const ViewModel& model,
                                         const std::vector<cv::KeyPoint>& keypoints, const HoughParams& params);

struct VerifyParams {
  // false: one least-squares fit over all the bin's matches, e over all of them ([ToF-handover]
  // §II.B as written, used for clustering). true: matches whose residual exceeds this fraction of
  // the view's maximum dimension (times the hypothesis' scale) are outliers: half a location bin,
  // the tolerance Lowe 2004 §7.4 uses.
  bool remove_outliers = true;
  double outlier_fraction = 0.125;
  int min_inliers = 3;
  // With remove_outliers, also drop matches whose residual exceeds sigma_clip x the current fit
  // error e (0: off): gross mismatches go, the spread-out distortion that e measures stays.
  double sigma_clip = 0;
  bool grow = true;  // with remove_outliers, Lowe 2004 §7.4: add the view's other matches that agree, then re-fit
};

struct Hypothesis {
  int view = 0;
  Similarity transform;  // view coordinates -> image pixels (the affine's nearest similarity when refined)
  std::vector<int> inliers;  // indices into the matches
  double error = 0;      // e over the inliers ([ToF-handover] §II.B; of the affine fit when refined)
  int votes = 0;         // size of the Hough bin it came from
  std::optional<Affine> affine;  // set by refine_affine
};

// Least-squares similarity of a bin's matches by the normal equations, optionally with iterative
// outlier removal; nullopt when fewer than min_inliers (and never fewer than 3) remain.
std::optional<Hypothesis> verify_bin(const std::vector<int>& bin, const std::vector<Match>& matches,
                                     const ViewModel& model, const std::vector<cv::KeyPoint>& keypoints,
                                     const VerifyParams& params);

// Lowe 2004 §7.4: the verified similarity refined to an affine fit of its inliers, with the same
// outlier tolerance (outlier_fraction x the view's maximum dimension x the scale), the view's other
// matches that agree added top-down, re-fitted until the set is stable. nullopt when fewer than
// max(4, min_inliers) remain (the caller keeps the similarity).
std::optional<Hypothesis> refine_affine(const Hypothesis& h, const std::vector<Match>& matches, const ViewModel& model,
                                        const std::vector<cv::KeyPoint>& keypoints, const VerifyParams& params);

}  // namespace graspflow::recognition
