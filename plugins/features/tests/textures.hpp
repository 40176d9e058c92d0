// Procedural textures for tests and benchmarks: deterministic in the seed, rich in the blob and
// corner structure SIFT responds to, and different enough between seeds that features of one
// never match another's (used as "object" and as "clutter").
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>

namespace graspflow::testdata {

// A bgr8 texture of random ellipses, rectangles, polygons and lines on a low-frequency background.
cv::Mat procedural_texture(int width, int height, std::uint64_t seed);

// Adds zero-mean Gaussian noise of `sigma` grey levels (in place, saturating).
void add_noise(cv::Mat& bgr, double sigma, std::uint64_t seed);

}  // namespace graspflow::testdata
