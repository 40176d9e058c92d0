// Latency histogram with logarithmic buckets (2% wide): bounded memory for any run length,
// quantiles accurate to the bucket width, exact count/mean/max.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "graspflow/runtime.hpp"

namespace graspflow::detail {

class Histogram {
 public:
  void add(double ns) {
    ns = std::max(ns, 1.0);
    const auto b = static_cast<std::size_t>(std::log(ns) * kPerLog);
    if (b >= buckets_.size()) buckets_.resize(b + 1, 0);
    ++buckets_[b];
    ++count_;
    sum_ += ns;
    max_ = std::max(max_, ns);
  }
  std::int64_t count() const { return count_; }
  LatencyStats stats() const {
    LatencyStats s;
    s.count = count_;
    if (!count_) return s;
    s.mean_ms = sum_ / count_ / 1e6;
    s.max_ms = max_ / 1e6;
    s.p50_ms = std::min(quantile(0.50), max_) / 1e6;
    s.p99_ms = std::min(quantile(0.99), max_) / 1e6;
    return s;
  }

 private:
  static constexpr double kPerLog = 50.5;  // 1 / ln(1.02)
  double quantile(double q) const {
    const double target = q * static_cast<double>(count_);
    double seen = 0;
    for (std::size_t b = 0; b < buckets_.size(); ++b) {
      seen += static_cast<double>(buckets_[b]);
      if (seen >= target && buckets_[b]) return std::exp((static_cast<double>(b) + 0.5) / kPerLog);
    }
    return max_;
  }
  std::vector<std::int64_t> buckets_;
  std::int64_t count_ = 0;
  double sum_ = 0, max_ = 0;
};

}  // namespace graspflow::detail
