// The 2D similarity transform of [ToF-handover] §II.B and its least-squares fit; the affine
// transform that refines a verified similarity (Lowe 2004 §7.4).
//
//   [u]   [m  -n] [x]   [tx]
//   [v] = [n   m] [y] + [ty],   m = s cos(theta), n = s sin(theta)
//
// Stacking two rows [x -y 1 0; y x 0 1] per match gives A x = b; the least-squares solution is
// the normal-equation solution x = (A^T A)^-1 A^T b, and the fit error is
// e = sqrt(2 ||A x - b||^2 / (r - 4)) with r the number of rows of A.
#pragma once

#include <opencv2/core.hpp>
#include <optional>
#include <vector>

namespace graspflow::recognition {

struct Similarity {
  double m = 1, n = 0, tx = 0, ty = 0;

  cv::Point2d apply(cv::Point2d p) const { return {m * p.x - n * p.y + tx, n * p.x + m * p.y + ty}; }
  // The inverse mapping (image -> model); requires scale() > 0.
  cv::Point2d invert(cv::Point2d q) const {
    const double d = m * m + n * n, x = q.x - tx, y = q.y - ty;
    return {(m * x + n * y) / d, (-n * x + m * y) / d};
  }
  double scale() const;
  double angle_deg() const;  // same sense as cv::KeyPoint::angle
};

// Least-squares similarity mapping `model[i]` to `image[i]` by the normal equations. nullopt when
// fewer than 2 pairs are given or A^T A is singular (all model points coincide).
std::optional<Similarity> fit_similarity(const std::vector<cv::Point2d>& model, const std::vector<cv::Point2d>& image);

// e = sqrt(2 ||A x - b||^2 / (r - 4)), r = 2 * pairs; needs at least 3 pairs (r - 4 > 0).
double similarity_error(const Similarity& t, const std::vector<cv::Point2d>& model,
                        const std::vector<cv::Point2d>& image);

// The 6-parameter affine map of Lowe 2004 §7.4: [u v]^T = [a b; c d] [x y]^T + [tx ty]^T. It
// follows a planar surface turned out of the image plane (a foreshortening a similarity cannot
// express), so a detection refined by it reports its centre and outline where they are.
struct Affine {
  double a = 1, b = 0, c = 0, d = 1, tx = 0, ty = 0;

  cv::Point2d apply(cv::Point2d p) const { return {a * p.x + b * p.y + tx, c * p.x + d * p.y + ty}; }
  cv::Point2d apply_linear(cv::Point2d p) const { return {a * p.x + b * p.y, c * p.x + d * p.y}; }
  // The similarity nearest to it (the rotation-and-scale part): m = (a + d) / 2, n = (c - b) / 2.
  Similarity nearest_similarity() const { return {0.5 * (a + d), 0.5 * (c - b), tx, ty}; }
};

// Least squares over the pairs: the x and y rows decouple into two 3-unknown problems
// [x y 1] (a b tx) = u and [x y 1] (c d ty) = v. nullopt for fewer than 3 pairs or collinear model
// points (A^T A singular).
std::optional<Affine> fit_affine(const std::vector<cv::Point2d>& model, const std::vector<cv::Point2d>& image);

// e = sqrt(2 ||A x - b||^2 / (r - 6)), r = 2 * pairs, as for the similarity with its 6 unknowns;
// needs at least 4 pairs.
double affine_error(const Affine& t, const std::vector<cv::Point2d>& model, const std::vector<cv::Point2d>& image);

}  // namespace graspflow::recognition
