#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>

#include "similarity.hpp"

namespace graspflow::recognition {
namespace {

std::vector<cv::Point2d> random_points(int n, std::uint64_t seed) {
  cv::RNG rng(seed);
  std::vector<cv::Point2d> p;
  for (int i = 0; i < n; ++i) p.emplace_back(rng.uniform(-200.0, 400.0), rng.uniform(-100.0, 300.0));
  return p;
}

TEST(Similarity, RecoversAKnownTransformExactlyFromNoiseFreeMatches) {
  cv::RNG rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    const double s = rng.uniform(0.2, 5.0), th = rng.uniform(-CV_PI, CV_PI);
    const Similarity truth{s * std::cos(th), s * std::sin(th), rng.uniform(-300.0, 300.0), rng.uniform(-300.0, 300.0)};
    const auto model = random_points(3 + trial % 20, static_cast<std::uint64_t>(trial));
    std::vector<cv::Point2d> image;
    for (const auto& p : model) image.push_back(truth.apply(p));
    const auto fit = fit_similarity(model, image);
    ASSERT_TRUE(fit);
    EXPECT_NEAR(fit->m, truth.m, 1e-9 * s);
    EXPECT_NEAR(fit->n, truth.n, 1e-9 * s);
    EXPECT_NEAR(fit->tx, truth.tx, 1e-7);
    EXPECT_NEAR(fit->ty, truth.ty, 1e-7);
    EXPECT_NEAR(fit->scale(), s, 1e-9 * s);
    EXPECT_NEAR(std::remainder(fit->angle_deg() - th * 180 / CV_PI, 360.0), 0.0, 1e-7);
    EXPECT_LT(similarity_error(*fit, model, image), 1e-7);
    for (const auto& p : model) EXPECT_LT(cv::norm(fit->invert(fit->apply(p)) - p), 1e-9);
  }
}

// The normal-equation solution is the least-squares one: no perturbation of it lowers ||Ax - b||.
TEST(Similarity, IsTheLeastSquaresSolutionUnderNoise) {
  cv::RNG rng(11);
  const Similarity truth{1.3, -0.4, 20, -5};
  const auto model = random_points(40, 3);
  std::vector<cv::Point2d> image;
  for (const auto& p : model) image.push_back(truth.apply(p) + cv::Point2d(rng.gaussian(2.0), rng.gaussian(2.0)));
  const auto fit = fit_similarity(model, image);
  ASSERT_TRUE(fit);
  auto sq = [&](const Similarity& t) {
    double s = 0;
    for (std::size_t i = 0; i < model.size(); ++i) {
      const cv::Point2d d = t.apply(model[i]) - image[i];
      s += d.dot(d);
    }
    return s;
  };
  const double best = sq(*fit);
  for (int k = 0; k < 4; ++k)
    for (double eps : {-1e-3, 1e-3}) {
      Similarity t = *fit;
      double* x[] = {&t.m, &t.n, &t.tx, &t.ty};
      *x[k] += eps;
      EXPECT_GT(sq(t), best);
    }
  EXPECT_NEAR(fit->m, truth.m, 0.01);
  EXPECT_NEAR(fit->n, truth.n, 0.01);
}

// e = sqrt(2 ||Ax - b||^2 / (r - 4)), computed here from A and b built row by row as in the seed.
TEST(Similarity, ErrorFollowsTheFormula) {
  cv::RNG rng(5);
  for (int n : {3, 4, 10, 57}) {
    const auto model = random_points(n, static_cast<std::uint64_t>(n));
    std::vector<cv::Point2d> image;
    for (const auto& p : model) image.push_back(cv::Point2d(0.8 * p.x + 0.1 * p.y + 3, -0.1 * p.x + 0.8 * p.y - 7) +
                                               cv::Point2d(rng.gaussian(3.0), rng.gaussian(3.0)));
    const auto t = fit_similarity(model, image);
    ASSERT_TRUE(t);
    cv::Mat A(2 * n, 4, CV_64F), b(2 * n, 1, CV_64F), x = (cv::Mat_<double>(4, 1) << t->m, t->n, t->tx, t->ty);
    for (int i = 0; i < n; ++i) {
      const double px = model[static_cast<std::size_t>(i)].x, py = model[static_cast<std::size_t>(i)].y;
      cv::Mat(cv::Matx14d(px, -py, 1, 0)).copyTo(A.row(2 * i));
      cv::Mat(cv::Matx14d(py, px, 0, 1)).copyTo(A.row(2 * i + 1));
      b.at<double>(2 * i) = image[static_cast<std::size_t>(i)].x;
      b.at<double>(2 * i + 1) = image[static_cast<std::size_t>(i)].y;
    }
    const double r = A.rows, res = cv::norm(A * x - b);
    const double expected = std::sqrt(2 * res * res / (r - 4));
    EXPECT_NEAR(similarity_error(*t, model, image), expected, 1e-9 * expected) << n << " matches";
    // And x is the normal-equation solution (A^T A)^-1 A^T b.
    const cv::Mat normal = (A.t() * A).inv() * A.t() * b;
    EXPECT_LT(cv::norm(normal - x), 1e-8);
  }
}

TEST(Similarity, DegenerateInputs) {
  EXPECT_FALSE(fit_similarity({{1, 2}}, {{3, 4}}));
  EXPECT_FALSE(fit_similarity({{1, 2}, {1, 2}, {1, 2}}, {{0, 0}, {5, 5}, {1, 1}})) << "all model points coincide";
  const std::vector<cv::Point2d> two{{0, 0}, {1, 0}};
  const auto t = fit_similarity(two, two);
  ASSERT_TRUE(t);
  EXPECT_TRUE(std::isinf(similarity_error(*t, two, two))) << "r - 4 = 0: e is undefined";
}

}  // namespace
}  // namespace graspflow::recognition
