#include "intrinsics.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <stdexcept>

namespace graspflow::calibration {

int Intrinsics::views_used() const {
  return static_cast<int>(std::count_if(views.begin(), views.end(), [](const ViewResidual& v) { return !v.rejected; }));
}

double view_rms(const std::vector<cv::Point3f>& object, const std::vector<cv::Point2f>& corners, const cv::Mat& rvec,
                const cv::Mat& tvec, const cv::Mat& K, const cv::Mat& dist) {
  std::vector<cv::Point2f> projected;
  cv::projectPoints(object, rvec, tvec, K, dist, projected);
  double sum = 0;
  for (std::size_t i = 0; i < corners.size(); ++i) {
    const cv::Point2f d = projected[i] - corners[i];
    sum += d.x * d.x + d.y * d.y;
  }
  return std::sqrt(sum / static_cast<double>(corners.size()));
}

std::vector<cv::Point3f> view_object_points(const View& v, const Board& board) {
  return v.object.empty() ? board.object_points() : v.object;
}

namespace {

void check_count(int n, int min_views, const std::string& what) {
  if (n < min_views)
    throw std::runtime_error(std::to_string(n) + " " + what + "; at least " + std::to_string(min_views) +
                             " are needed (more views, at different angles and distances, give a better calibration)");
}

// Calibrates with the views not rejected; fills K, dist, rms, poses and every used view's RMS.
void solve(const std::vector<View>& views, const Board& board, const IntrinsicsOptions& o, Intrinsics& r) {
  std::vector<std::vector<cv::Point3f>> obj;
  std::vector<std::vector<cv::Point2f>> img;
  for (std::size_t i = 0; i < views.size(); ++i)
    if (!r.views[i].rejected) obj.push_back(view_object_points(views[i], board)), img.push_back(views[i].corners);
  const int flags = o.rational ? cv::CALIB_RATIONAL_MODEL : 0;
  r.K = cv::Mat();
  r.dist = cv::Mat();
  r.rms = cv::calibrateCamera(obj, img, r.image_size, r.K, r.dist, r.rvecs, r.tvecs, flags,
                              {cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-9});
  std::size_t k = 0;
  for (std::size_t i = 0; i < views.size(); ++i)
    if (!r.views[i].rejected) {
      r.views[i].rms = view_rms(obj[k], views[i].corners, r.rvecs[k], r.tvecs[k], r.K, r.dist);
      ++k;
    }
}

}  // namespace

Intrinsics calibrate_intrinsics(const std::vector<View>& views, cv::Size image_size, const Board& board,
                                const IntrinsicsOptions& o) {
  check_count(static_cast<int>(views.size()), o.min_views, "views with the board found");
  const std::size_t n = board.object_points().size();
  for (const View& v : views) {
    if (v.object.empty() && v.corners.size() != n)
      throw std::invalid_argument(v.name + ": " + std::to_string(v.corners.size()) + " corners, the board has " + std::to_string(n));
    if (!v.object.empty() && v.object.size() != v.corners.size())
      throw std::invalid_argument(v.name + ": " + std::to_string(v.corners.size()) + " corners but " +
                                  std::to_string(v.object.size()) + " board points");
    // A partial view with fewer points than this leaves its homography (so its pose) barely
    // determined.
    if (!v.object.empty() && static_cast<int>(v.corners.size()) < kMinCharucoCorners)
      throw std::invalid_argument(v.name + ": " + std::to_string(v.corners.size()) + " corners, at least " +
                                  std::to_string(kMinCharucoCorners) + " are needed");
  }
  Intrinsics r;
  r.image_size = image_size;
  for (const View& v : views) r.views.push_back({v.name, 0, false});
  solve(views, board, o, r);

  // Outliers one at a time, the worst first: a bad view drags the others' residuals up too, so
  // judging them all against the first solution would drop good views with it.
  for (;;) {
    std::vector<double> rms;
    std::size_t worst = 0;
    for (std::size_t i = 0; i < r.views.size(); ++i) {
      if (r.views[i].rejected) continue;
      rms.push_back(r.views[i].rms);
      if (r.views[worst].rejected || r.views[i].rms > r.views[worst].rms) worst = i;
    }
    std::nth_element(rms.begin(), rms.begin() + static_cast<long>(rms.size() / 2), rms.end());
    const double median = rms[rms.size() / 2];
    ViewResidual& v = r.views[worst];
    if (!(v.rms > o.outlier_factor * median && v.rms > o.min_outlier_px)) break;
    v.rejected = true;
    r.warnings.push_back(v.name + ": reprojection error " + std::to_string(v.rms) + " px, over " + std::to_string(o.outlier_factor) +
                         "x the median view's; left out");
    check_count(r.views_used(), o.min_views, "views left after leaving out the outliers");
    solve(views, board, o, r);
  }

  // Coverage: the cells of a coverage_grid x coverage_grid split of the image holding a corner.
  const int g = std::max(1, o.coverage_grid);
  std::vector<bool> hit(static_cast<std::size_t>(g * g), false);
  for (std::size_t i = 0; i < views.size(); ++i) {
    if (r.views[i].rejected) continue;
    for (const cv::Point2f& p : views[i].corners) {
      const int cx = std::clamp(static_cast<int>(p.x * g / image_size.width), 0, g - 1);
      const int cy = std::clamp(static_cast<int>(p.y * g / image_size.height), 0, g - 1);
      hit[static_cast<std::size_t>(cy * g + cx)] = true;
    }
  }
  r.coverage = static_cast<double>(std::count(hit.begin(), hit.end(), true)) / static_cast<double>(hit.size());
  if (r.coverage < o.min_coverage)
    r.warnings.push_back("the views cover " + std::to_string(static_cast<int>(std::lround(r.coverage * 100))) +
                         "% of the image (cells of a " + std::to_string(g) + "x" + std::to_string(g) +
                         " grid); the distortion near the uncovered edges and corners is extrapolated: add views with the "
                         "board there");
  return r;
}

}  // namespace graspflow::calibration
