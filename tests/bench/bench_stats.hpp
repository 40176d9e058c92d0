// Summaries of repeated timings shared by the benchmark programs here: the median and the
// coefficient of variation (the run-to-run spread a ratio is judged against).
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

namespace graspflow::bench {

inline double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Sample standard deviation / mean, percent; 0 for fewer than 2 values.
inline double cv_percent(const std::vector<double>& v) {
  if (v.size() < 2) return 0;
  double mean = 0, sq = 0;
  for (double x : v) mean += x;
  mean /= static_cast<double>(v.size());
  for (double x : v) sq += (x - mean) * (x - mean);
  return mean > 0 ? 100.0 * std::sqrt(sq / static_cast<double>(v.size() - 1)) / mean : 0;
}

}  // namespace graspflow::bench
