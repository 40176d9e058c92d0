// Recognition of a view-clustered model in a frame's features: per-view SIFT matching with the
// ratio test, Hough clustering and least-squares verification ([ToF-handover] §II.B), then the
// object centre proposed by the matched features ([ToF-handover] §II.D).
#pragma once

#include <memory>

#include "graspflow/types/features.hpp"
#include "graspflow/types/object_poses.hpp"
#include "matching.hpp"
#include "model.hpp"

namespace graspflow::recognition {

struct RecognizerParams {
  MatchParams match;
  HoughParams hough;
  VerifyParams verify{true, 0.125, 10, 0.0, true};  // >= 10 inliers: chance clusters in clutter reach ~9
  // Accept a hypothesis when e <= max_error_fraction x the training-image dimension x its scale:
  // the clustering threshold T of [ToF-handover] §II.B, carried to the frame's scale.
  double max_error_fraction = 0.05;
  int max_objects = 1;  // instances reported per frame
  int max_bins = 50;    // Hough bins verified per frame, largest first
  // Lowe 2004 §7.4: refine each verified similarity to an affine fit of its inliers before the
  // centre and the box are reported (a surface turned out of the image plane is foreshortened,
  // which a similarity cannot follow); false: report the similarity's.
  bool refine_affine = true;
};

struct Recognition {
  Hypothesis hypothesis;
  cv::Point2d centre;     // median of the centres the inlier features propose
  double scale = 0;       // image size / model view size
  double angle_deg = 0;   // in-plane rotation, cv::KeyPoint::angle sense
  cv::RotatedRect box;    // the view's object outline transformed into the image: its minimum-area box
  cv::Rect2f bounds;      // and its axis-aligned bounding box
  double score = 0;       // inliers / ratio-test matches to that view
  std::vector<cv::Point2d> proposed_centres;  // one per inlier ([ToF-handover] §II.D)
  std::vector<float> relative_depths;        // the inliers' model depths (NaN: unknown), same order
  std::vector<cv::Point2d> inlier_pixels;    // where the inliers were seen in the image, same order
};

// The image-plane pose of a recognition of `model`: id and size the model's, pixel = the centre the
// inliers propose, scale, angle, box = the outline's bounds, inliers, confidence = score, and one
// vote per inlier ([ToF-handover] §II.D).
ObjectPose image_pose(const Recognition& r, const ViewModel& model);

class Recognizer {
 public:
  Recognizer(ViewModel model, const RecognizerParams& params);
  std::vector<Recognition> recognize(const Features& features);
  const ViewModel& model() const { return model_; }

 private:
  Recognition describe(const Hypothesis& h, const std::vector<Match>& matches, const Features& f,
                       const std::vector<int>& per_view) const;
  ViewModel model_;
  RecognizerParams params_;
  std::unique_ptr<ViewMatcher> matcher_;
};

}  // namespace graspflow::recognition
