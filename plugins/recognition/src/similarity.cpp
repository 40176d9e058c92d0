#include "similarity.hpp"

#include <cmath>
#include <limits>

namespace graspflow::recognition {

double Similarity::scale() const { return std::hypot(m, n); }
double Similarity::angle_deg() const { return std::atan2(n, m) * 180.0 / CV_PI; }

std::optional<Similarity> fit_similarity(const std::vector<cv::Point2d>& model, const std::vector<cv::Point2d>& image) {
  CV_Assert(model.size() == image.size());
  if (model.size() < 2) return std::nullopt;
  // Accumulate A^T A and A^T b directly from the rows [x -y 1 0 | u] and [y x 0 1 | v] instead of
  // forming A: the same normal equations, without a 2N x 4 matrix per hypothesis.
  cv::Matx44d ata = cv::Matx44d::zeros();
  cv::Vec4d atb(0, 0, 0, 0);
  for (std::size_t i = 0; i < model.size(); ++i) {
    const double x = model[i].x, y = model[i].y;
    const cv::Vec4d r1(x, -y, 1, 0), r2(y, x, 0, 1);
    for (int a = 0; a < 4; ++a) {
      for (int b = 0; b < 4; ++b) ata(a, b) += r1[a] * r1[b] + r2[a] * r2[b];
      atb[a] += r1[a] * image[i].x + r2[a] * image[i].y;
    }
  }
  // A^T A is singular when all model points coincide; a relative test on its eigenvalues also
  // catches the nearly singular case that Cholesky would let through with rounding noise.
  cv::Mat eig;
  cv::eigen(cv::Mat(ata), eig);
  if (!(eig.at<double>(3) > 1e-12 * eig.at<double>(0))) return std::nullopt;
  cv::Vec4d x;
  if (!cv::solve(ata, atb, x, cv::DECOMP_CHOLESKY)) return std::nullopt;
  Similarity t{x[0], x[1], x[2], x[3]};
  if (!std::isfinite(t.m) || !std::isfinite(t.n) || !std::isfinite(t.tx) || !std::isfinite(t.ty)) return std::nullopt;
  return t;
}

double similarity_error(const Similarity& t, const std::vector<cv::Point2d>& model,
                        const std::vector<cv::Point2d>& image) {
  CV_Assert(model.size() == image.size());
  const double r = 2.0 * static_cast<double>(model.size());
  if (r <= 4) return std::numeric_limits<double>::infinity();
  double sq = 0;  // ||A x - b||^2: the squared residuals of both rows of every pair
  for (std::size_t i = 0; i < model.size(); ++i) {
    const cv::Point2d d = t.apply(model[i]) - image[i];
    sq += d.x * d.x + d.y * d.y;
  }
  return std::sqrt(2.0 * sq / (r - 4.0));
}

std::optional<Affine> fit_affine(const std::vector<cv::Point2d>& model, const std::vector<cv::Point2d>& image) {
  CV_Assert(model.size() == image.size());
  if (model.size() < 3) return std::nullopt;
  // Both halves share A^T A = sum [x y 1]^T [x y 1].
  cv::Matx33d ata = cv::Matx33d::zeros();
  cv::Vec3d atu(0, 0, 0), atv(0, 0, 0);
  for (std::size_t i = 0; i < model.size(); ++i) {
    const cv::Vec3d r(model[i].x, model[i].y, 1);
    for (int j = 0; j < 3; ++j) {
      for (int k = 0; k < 3; ++k) ata(j, k) += r[j] * r[k];
      atu[j] += r[j] * image[i].x;
      atv[j] += r[j] * image[i].y;
    }
  }
  cv::Mat eig;
  cv::eigen(cv::Mat(ata), eig);
  if (!(eig.at<double>(2) > 1e-12 * eig.at<double>(0))) return std::nullopt;
  cv::Vec3d x, y;
  if (!cv::solve(ata, atu, x, cv::DECOMP_CHOLESKY) || !cv::solve(ata, atv, y, cv::DECOMP_CHOLESKY)) return std::nullopt;
  Affine t{x[0], x[1], y[0], y[1], x[2], y[2]};
  for (double v : {t.a, t.b, t.c, t.d, t.tx, t.ty})
    if (!std::isfinite(v)) return std::nullopt;
  return t;
}

double affine_error(const Affine& t, const std::vector<cv::Point2d>& model, const std::vector<cv::Point2d>& image) {
  CV_Assert(model.size() == image.size());
  const double r = 2.0 * static_cast<double>(model.size());
  if (r <= 6) return std::numeric_limits<double>::infinity();
  double sq = 0;
  for (std::size_t i = 0; i < model.size(); ++i) {
    const cv::Point2d e = t.apply(model[i]) - image[i];
    sq += e.x * e.x + e.y * e.y;
  }
  return std::sqrt(2.0 * sq / (r - 6.0));
}

}  // namespace graspflow::recognition
