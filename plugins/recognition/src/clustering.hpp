// Lowe's view clustering ([ToF-handover] §II.B): training images join a 2.5D model one by one.
//
//  - the first image founds the model: all its SIFT features with location, orientation, scale;
//  - a later image is matched to every model view (SIFT matching, Hough transform, least-squares
//    similarity verification), and e is compared with T = 0.05 x the maximum training-image
//    dimension:
//      1) matches a view but e > T  -> a new model view, linked to the matched one;
//      2) matches a view and e <= T -> merged: all its features are transformed into the view's
//         coordinates by the similarity solution;
//      3) matches no view            -> a new, unlinked cluster.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "graspflow/types/features.hpp"
#include "matching.hpp"
#include "model.hpp"
#include "sift.hpp"

namespace graspflow::recognition {

struct ClusterParams {
  MatchParams match;
  HoughParams hough;
  // The similarity is fitted to a bin's matches, then every match of the view within a location
  // bin (0.25 x the view's dimension) joins and gross mismatches beyond 3 e are dropped: a wider
  // tolerance than recognition's, because e must measure the distortion between the views, not
  // only the part of it a tight outlier test lets through. A view "matches" (cases 1 and 2)
  // with at least 8 such matches: chance bins between unrelated textures reach ~7.
  VerifyParams verify{true, 0.25, 8, 3.0, true};
  double threshold_fraction = 0.05;     // T = 0.05 x the maximum training-image dimension
  // Lowe 2001: a merged feature "very similar to previous ones (distance less than a third that
  // of the closest non-matching feature)" adds nothing and is dropped. 0 keeps every feature.
  double duplicate_ratio = 1.0 / 3.0;
  int max_bins = 30;  // Hough bins verified per training image, largest first
  int bins_per_view = 1;  // a view is judged by its largest bin(s)
  // e is measured against the view's founding image: matches count at their root only when that
  // root was seen in the founding image. Features merged later still help to find matches, but
  // their positions are similarity approximations of other viewpoints; measuring against them
  // lets a view drift along a sequence of small steps, so that it no longer means "views within
  // ~20 degrees of this one" ([ToF-handover] §II.B).
  bool measure_from_founding_image = true;
};

struct TrainingImage {
  std::string name;
  cv::Mat grey;   // CV_8U
  cv::Mat mask;   // optional CV_8U, non-zero on the object: limits the features, gives centre and extent
  cv::Mat depth;  // optional CV_32F metres, same size; NaN or 0 = unknown
  // Optional: where the object's 3D centre is in this image and its depth along the optical axis
  // ([ToF-handover] §II.D: "the 3D coordinate of the object's center was recorded"). Given, the
  // features point to it and their depths are relative to it; else the mask's centroid and the
  // median depth of the visible surface stand in.
  std::optional<cv::Point2f> centre;
  std::optional<float> centre_depth;
};

enum class ClusterCase { NewCluster, NewLinkedView, Merged };
const char* to_string(ClusterCase c);

// What one training image did to the model.
struct TrainingStep {
  ClusterCase kind = ClusterCase::NewCluster;
  int view = 0;         // the view it founded or joined
  int matched_view = -1;  // the best-matching existing view (-1: none)
  double error = std::numeric_limits<double>::quiet_NaN();  // e against matched_view
  double threshold = 0;  // T
  int features = 0;      // SIFT features of the image
  int inliers = 0;       // verified matches to matched_view
  int added = 0;         // features that went into the model
  std::optional<Similarity> transform;  // matched view -> this image
};

class ViewClusterer {
 public:
  ViewClusterer(const features::SiftParams& sift, const ClusterParams& params, std::string name,
                Eigen::Vector3d object_size = Eigen::Vector3d::Zero());
  ~ViewClusterer();
  ViewClusterer(const ViewClusterer&) = delete;  // the matcher refers to model_
  ViewClusterer& operator=(const ViewClusterer&) = delete;

  // Extracts SIFT features of the image (inside its mask) and clusters them into the model.
  TrainingStep add(const TrainingImage& image);
  // The same from features computed elsewhere; `centre` and `extent` locate the object in the
  // image, `depth` (optional) gives each feature's depth.
  // `mask` (optional) also gives the object's outline.
  // `centre_depth` (optional) is the centre's depth the features' depths are relative to (else the
  // median depth of the visible surface under the mask).
  TrainingStep add(const Features& f, const std::string& name, cv::Point2f centre, cv::Rect2f extent,
                   const cv::Mat& depth = {}, const cv::Mat& mask = {}, std::optional<float> centre_depth = std::nullopt);

  const ViewModel& model() const { return model_; }

 private:
  TrainingStep found_view(const Features& f, const std::string& name, cv::Point2f centre, cv::Rect2f extent,
                          const cv::Mat& depth, const cv::Mat& mask, std::optional<float> centre_depth,
                          TrainingStep step);
  features::SiftExtractor sift_;
  ClusterParams params_;
  ViewModel model_;
  std::unique_ptr<ViewMatcher> matcher_;
};

// Depth of the object centre: the median of the valid depths under the mask (or the whole image).
std::optional<float> centre_depth(const cv::Mat& depth, const cv::Mat& mask);

}  // namespace graspflow::recognition
