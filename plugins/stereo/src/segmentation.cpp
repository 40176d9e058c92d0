#include "segmentation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <random>
#include <stdexcept>

namespace graspflow::stereo {

namespace {
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

void require_disparity(const cv::Mat& d, const char* what) {
  if (d.empty()) throw std::invalid_argument(std::string(what) + " is empty");
  if (d.type() != CV_32FC1) throw std::invalid_argument(std::string(what) + " must be CV_32F (one channel of pixels)");
}
}  // namespace

void check(const MatcherParams& p) {
  if (p.algorithm != "sgbm" && p.algorithm != "bm")
    throw std::invalid_argument("parameter 'algorithm' must be sgbm or bm, not '" + p.algorithm + "'");
  if (p.num_disparities <= 0 || p.num_disparities % 16 != 0)
    throw std::invalid_argument("parameter 'num_disparities' must be a positive multiple of 16 (OpenCV), not " +
                                std::to_string(p.num_disparities));
  if (p.block_size < 1 || p.block_size % 2 == 0)
    throw std::invalid_argument("parameter 'block_size' must be odd and >= 1, not " + std::to_string(p.block_size));
  if (p.algorithm == "bm" && (p.block_size < 5 || p.block_size > 255))
    throw std::invalid_argument("parameter 'block_size' must be 5..255 for bm (OpenCV's StereoBM), not " +
                                std::to_string(p.block_size));
  if (p.p2 != 0 && p.p2 <= p.p1)
    throw std::invalid_argument("parameter 'p2' must be greater than 'p1' (OpenCV's StereoSGBM)");
  if (p.mode != "sgbm" && p.mode != "hh" && p.mode != "sgbm_3way" && p.mode != "hh4")
    throw std::invalid_argument("parameter 'mode' must be sgbm, hh, sgbm_3way or hh4, not '" + p.mode + "'");
}

DisparityMatcher::DisparityMatcher(const MatcherParams& p) : params_(p) {
  check(p);
  if (p.algorithm == "bm") {
    auto bm = cv::StereoBM::create(p.num_disparities, p.block_size);
    bm->setMinDisparity(p.min_disparity);
    bm->setPreFilterCap(std::clamp(p.pre_filter_cap, 1, 63));
    bm->setUniquenessRatio(p.uniqueness_ratio);
    bm->setSpeckleWindowSize(p.speckle_window_size);
    bm->setSpeckleRange(p.speckle_range * 16);
    bm->setDisp12MaxDiff(p.disp12_max_diff);
    bm->setTextureThreshold(p.texture_threshold);
    matcher_ = bm;
  } else {
    const int area = p.block_size * p.block_size;
    const int mode = p.mode == "hh" ? cv::StereoSGBM::MODE_HH
                     : p.mode == "sgbm_3way" ? cv::StereoSGBM::MODE_SGBM_3WAY
                     : p.mode == "hh4" ? cv::StereoSGBM::MODE_HH4 : cv::StereoSGBM::MODE_SGBM;
    matcher_ = cv::StereoSGBM::create(p.min_disparity, p.num_disparities, p.block_size, p.p1 ? p.p1 : 8 * area,
                                      p.p2 ? p.p2 : 32 * area, p.disp12_max_diff, p.pre_filter_cap, p.uniqueness_ratio,
                                      p.speckle_window_size, p.speckle_range * 16, mode);
  }
}

cv::Mat DisparityMatcher::compute(const cv::Mat& left, const cv::Mat& right) {
  if (left.empty() || right.empty()) throw std::invalid_argument("an input view is empty");
  if (left.size() != right.size())
    throw std::invalid_argument("the views differ in size (" + std::to_string(left.cols) + "x" + std::to_string(left.rows) +
                                " and " + std::to_string(right.cols) + "x" + std::to_string(right.rows) + ")");
  if (left.type() != CV_8UC1 || right.type() != CV_8UC1) throw std::invalid_argument("the views must be 8-bit grey");
  cv::Mat out = match(left, right);
  if (params_.lr_tolerance < 0) return out;
  // The right view's disparity: the mirrored pair matched the same way, mirrored back.
  cv::Mat fl, fr;
  cv::flip(right, fl, 1);
  cv::flip(left, fr, 1);
  cv::Mat rd;
  cv::flip(match(fl, fr), rd, 1);
  const float tol = float(params_.lr_tolerance);
  for (int y = 0; y < out.rows; ++y) {
    float* o = out.ptr<float>(y);
    const float* r = rd.ptr<float>(y);
    for (int x = 0; x < out.cols; ++x) {
      if (!valid_disparity(o[x])) continue;
      const int xr = int(std::lround(x - o[x]));
      if (xr < 0 || !valid_disparity(r[xr]) || std::abs(r[xr] - o[x]) > tol) o[x] = kNaN;
    }
  }
  return out;
}

cv::Mat DisparityMatcher::match(const cv::Mat& left, const cv::Mat& right) {
  cv::Mat raw;  // CV_16S, 4 fractional bits; (min_disparity - 1) * 16 where there is no match
  matcher_->compute(left, right, raw);
  cv::Mat out(raw.size(), CV_32F);
  const int invalid_below = params_.min_disparity * 16;
  for (int y = 0; y < raw.rows; ++y) {
    const short* r = raw.ptr<short>(y);
    float* o = out.ptr<float>(y);
    for (int x = 0; x < raw.cols; ++x) o[x] = r[x] < invalid_below || r[x] <= 0 ? kNaN : r[x] / 16.0f;
  }
  return out;
}

DisparityAverager::DisparityAverager(int frames, int min_valid) : frames_(frames), min_valid_(min_valid) {
  if (frames < 1) throw std::invalid_argument("parameter 'frames' must be >= 1");
  if (min_valid < 1 || min_valid > frames)
    throw std::invalid_argument("parameter 'min_valid' must be 1..frames (" + std::to_string(frames) + ")");
}

cv::Mat DisparityAverager::add(const cv::Mat& d) {
  require_disparity(d, "disparity");
  if (!window_.empty() && window_.front().size() != d.size()) window_.clear();
  if (window_.empty()) {
    sum_ = cv::Mat::zeros(d.size(), CV_64F);
    count_ = cv::Mat::zeros(d.size(), CV_32S);
  }
  auto accumulate = [&](const cv::Mat& m, int sign) {
    for (int y = 0; y < m.rows; ++y) {
      const float* v = m.ptr<float>(y);
      double* s = sum_.ptr<double>(y);
      int* c = count_.ptr<int>(y);
      for (int x = 0; x < m.cols; ++x)
        if (valid_disparity(v[x])) s[x] += sign * double(v[x]), c[x] += sign;
    }
  };
  window_.push_back(d);  // shared, never written: the sender's Mat stays as it was
  accumulate(d, +1);
  if (int(window_.size()) > frames_) {
    accumulate(window_.front(), -1);
    window_.pop_front();
  }
  cv::Mat out(d.size(), CV_32F);
  const int need = std::min(min_valid_, int(window_.size()));
  for (int y = 0; y < d.rows; ++y) {
    const double* s = sum_.ptr<double>(y);
    const int* c = count_.ptr<int>(y);
    float* o = out.ptr<float>(y);
    for (int x = 0; x < d.cols; ++x) o[x] = c[x] >= need && c[x] > 0 ? float(s[x] / c[x]) : kNaN;
  }
  return out;
}

cv::Mat v_disparity(const cv::Mat& d, int max_disparity) {
  require_disparity(d, "disparity");
  cv::Mat v = cv::Mat::zeros(d.rows, max_disparity + 1, CV_32S);
  for (int y = 0; y < d.rows; ++y) {
    const float* row = d.ptr<float>(y);
    int* out = v.ptr<int>(y);
    for (int x = 0; x < d.cols; ++x) {
      if (!valid_disparity(row[x])) continue;
      const int k = int(row[x] + 0.5f);
      if (k <= max_disparity) ++out[k];
    }
  }
  return v;
}

GroundLine fit_ground_line(const cv::Mat& d, const GroundLineParams& p) {
  GroundLine best;
  int max_disparity = p.max_disparity;
  if (max_disparity <= 0) {  // the largest disparity in the map
    require_disparity(d, "disparity");
    float top = 0;
    for (int y = 0; y < d.rows; ++y) {
      const float* row = d.ptr<float>(y);
      for (int x = 0; x < d.cols; ++x)
        if (valid_disparity(row[x])) top = std::max(top, row[x]);
    }
    max_disparity = std::max(1, int(std::ceil(top)) + 1);
  }
  const cv::Mat v = v_disparity(d, max_disparity);
  // Per row, prefix sums of the cells that count as evidence: a line's support is then two
  // lookups per row.
  cv::Mat prefix = cv::Mat::zeros(v.rows, v.cols + 1, CV_64F);
  std::vector<cv::Point> cells;
  std::vector<double> cumulative;
  double total = 0;
  long valid = 0;
  for (int y = 0; y < v.rows; ++y) {
    const int* row = v.ptr<int>(y);
    double* pre = prefix.ptr<double>(y);
    for (int k = 0; k < v.cols; ++k) {
      valid += row[k];
      const double w = row[k] >= p.min_cell_count ? row[k] : 0;
      pre[k + 1] = pre[k] + w;
      if (w > 0) {
        cells.emplace_back(k, y);
        total += w;
        cumulative.push_back(total);
      }
    }
  }
  if (valid == 0) {
    best.why = "the disparity map has no valid pixel";
    return best;
  }
  if (cells.size() < 2) {
    best.why = "fewer than 2 v-disparity cells hold " + std::to_string(p.min_cell_count) + " pixels or more";
    return best;
  }
  auto support = [&](double p1, double p2) {
    double s = 0;
    for (int y = 0; y < v.rows; ++y) {
      const double c = p1 * y + p2;
      const int lo = std::max(0, int(std::ceil(c - p.inlier_distance)));
      const int hi = std::min(v.cols - 1, int(std::floor(c + p.inlier_distance)));
      if (hi >= lo) s += prefix.at<double>(y, hi + 1) - prefix.at<double>(y, lo);
    }
    return s;
  };
  std::mt19937_64 rng(p.seed);
  std::uniform_real_distribution<double> u(0.0, total);
  auto draw = [&] {
    const auto it = std::lower_bound(cumulative.begin(), cumulative.end(), u(rng));
    return cells[std::min<std::size_t>(cells.size() - 1, std::size_t(it - cumulative.begin()))];
  };
  double best_support = -1, b1 = 0, b2 = 0;
  for (int i = 0; i < p.iterations; ++i) {
    const cv::Point a = draw(), b = draw();
    if (std::abs(a.y - b.y) < 4) continue;  // rows too close: the slope is noise
    const double p1 = double(b.x - a.x) / double(b.y - a.y);
    const double p2 = a.x - p1 * a.y;
    const double s = support(p1, p2);
    if (s > best_support) best_support = s, b1 = p1, b2 = p2;
  }
  if (best_support < 0) {
    best.why = "the v-disparity evidence spans too few image rows for a line";
    return best;
  }
  // Least squares over the pixels near the line, twice (the second pass on the refined line).
  for (int pass = 0; pass < 2; ++pass) {
    double syy = 0, sy = 0, sd = 0, syd = 0, n = 0;
    for (int y = 0; y < d.rows; ++y) {
      const float* row = d.ptr<float>(y);
      const double c = b1 * y + b2;
      for (int x = 0; x < d.cols; ++x)
        if (valid_disparity(row[x]) && std::abs(row[x] - c) <= p.inlier_distance)
          syy += double(y) * y, sy += y, sd += row[x], syd += double(y) * row[x], n += 1;
    }
    const double det = n * syy - sy * sy;
    if (n < 2 || std::abs(det) < 1e-9) break;
    b1 = (n * syd - sy * sd) / det;
    b2 = (sd - b1 * sy) / n;
  }
  double sq = 0;
  long m = 0;
  for (int y = 0; y < d.rows; ++y) {
    const float* row = d.ptr<float>(y);
    const double c = b1 * y + b2;
    for (int x = 0; x < d.cols; ++x)
      if (valid_disparity(row[x]) && std::abs(row[x] - c) <= p.inlier_distance) sq += (row[x] - c) * (row[x] - c), ++m;
  }
  best.p1 = b1;
  best.p2 = b2;
  best.support = double(m) / double(valid);
  best.rms = m ? std::sqrt(sq / double(m)) : 0;
  if (best.support < p.min_support) {
    best.why = "the best line d = " + std::to_string(b1) + " y + " + std::to_string(b2) + " holds " +
               std::to_string(int(100 * best.support)) + "% of the valid pixels (min_support " +
               std::to_string(int(100 * p.min_support)) + "%): no ground plane in view";
    return best;
  }
  best.found = true;
  return best;
}

cv::Mat remove_ground(const cv::Mat& d, const GroundLine& line, double threshold, bool drop_below) {
  require_disparity(d, "disparity");
  cv::Mat out = d.clone();
  for (int y = 0; y < out.rows; ++y) {
    float* row = out.ptr<float>(y);
    const double c = line.p1 * y + line.p2;
    for (int x = 0; x < out.cols; ++x) {
      if (!valid_disparity(row[x])) {
        row[x] = kNaN;
        continue;
      }
      const double r = row[x] - c;
      if (std::abs(r) < threshold || (drop_below && r < 0)) row[x] = kNaN;
    }
  }
  return out;
}

cv::Mat open_disparity(const cv::Mat& d, int width, int height, int shape, int iterations) {
  require_disparity(d, "disparity");
  if (width < 1 || height < 1) throw std::invalid_argument("the opening's element must be at least 1x1");
  cv::Mat mask(d.size(), CV_8U);
  for (int y = 0; y < d.rows; ++y) {
    const float* row = d.ptr<float>(y);
    auto* m = mask.ptr<std::uint8_t>(y);
    for (int x = 0; x < d.cols; ++x) m[x] = valid_disparity(row[x]) ? 255 : 0;
  }
  cv::Mat opened;
  cv::morphologyEx(mask, opened, cv::MORPH_OPEN, cv::getStructuringElement(shape, cv::Size(width, height)),
                   cv::Point(-1, -1), iterations);
  cv::Mat out(d.size(), CV_32F, cv::Scalar(kNaN));
  d.copyTo(out, opened);
  return out;
}

std::vector<Region> grow_regions(const cv::Mat& d, const RegionParams& p) {
  require_disparity(d, "disparity");
  cv::Mat labels(d.size(), CV_32S, cv::Scalar(-1));
  struct Grown {
    int label, area;
    double sum;
    cv::Rect box;
    bool border;
  };
  std::vector<Grown> grown;
  std::vector<cv::Point> stack;
  const int w = d.cols, h = d.rows;
  static const int dx[8] = {1, -1, 0, 0, 1, 1, -1, -1}, dy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  const int neighbours = p.eight_connected ? 8 : 4;
  int next = 0;
  for (int y0 = 0; y0 < h; ++y0)
    for (int x0 = 0; x0 < w; ++x0) {
      if (labels.at<int>(y0, x0) >= 0 || !valid_disparity(d.at<float>(y0, x0))) continue;
      Grown g{next, 0, 0, cv::Rect(x0, y0, 1, 1), false};
      int x_min = x0, x_max = x0, y_min = y0, y_max = y0;
      labels.at<int>(y0, x0) = next;
      stack.assign(1, cv::Point(x0, y0));
      while (!stack.empty()) {
        const cv::Point q = stack.back();
        stack.pop_back();
        const float dq = d.at<float>(q);
        ++g.area;
        g.sum += dq;
        x_min = std::min(x_min, q.x), x_max = std::max(x_max, q.x), y_min = std::min(y_min, q.y), y_max = std::max(y_max, q.y);
        for (int k = 0; k < neighbours; ++k) {
          const int nx = q.x + dx[k], ny = q.y + dy[k];
          if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
          int& l = labels.at<int>(ny, nx);
          if (l >= 0) continue;
          const float dn = d.at<float>(ny, nx);
          if (!valid_disparity(dn) || !(std::abs(dn - dq) < p.threshold)) continue;
          l = next;
          stack.emplace_back(nx, ny);
        }
      }
      g.box = cv::Rect(x_min, y_min, x_max - x_min + 1, y_max - y_min + 1);
      g.border = x_min == 0 || y_min == 0 || x_max == w - 1 || y_max == h - 1;
      if (g.area >= p.min_area) grown.push_back(g);
      ++next;
    }
  std::sort(grown.begin(), grown.end(), [](const Grown& a, const Grown& b) { return a.area > b.area; });
  std::vector<Region> out;
  out.reserve(grown.size());
  for (const Grown& g : grown) {
    Region r;
    r.box = g.box;
    r.area = g.area;
    r.mean_disparity = g.sum / g.area;
    r.touches_border = g.border;
    r.mask = cv::Mat::zeros(d.size(), CV_8U);
    for (int y = g.box.y; y < g.box.y + g.box.height; ++y) {
      const int* l = labels.ptr<int>(y);
      auto* m = r.mask.ptr<std::uint8_t>(y);
      for (int x = g.box.x; x < g.box.x + g.box.width; ++x)
        if (l[x] == g.label) m[x] = 255;
    }
    out.push_back(std::move(r));
  }
  return out;
}

double valid_fraction(const cv::Mat& d) {
  if (d.empty()) return 0;
  long n = 0;
  for (int y = 0; y < d.rows; ++y) {
    const float* row = d.ptr<float>(y);
    for (int x = 0; x < d.cols; ++x) n += valid_disparity(row[x]);
  }
  return double(n) / double(d.total());
}

}  // namespace graspflow::stereo
