// Structure from stereo ([Stereo-RT100] §4.1–4.2): disparity from a rectified pair, averaging over
// M frames, ground removal on the v-disparity map (d = P1 y + P2, eqs. 5–6), opening, and
// 8-neighbour region growing. Free functions on cv::Mat, shared by the nodes, the error-analysis
// tool, the benchmark and the tests.
//
// Disparity maps here are CV_32F pixels of the left view; NaN marks an unknown pixel (a value
// <= 0 is read as unknown too, as graspflow::Disparity documents).
#pragma once

#include <deque>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace graspflow::stereo {

inline bool valid_disparity(float d) { return d > 0 && d < 1e6f; }  // false for NaN

// ---- disparity ([Stereo-RT100] §3: the Triclops' own matcher; here OpenCV's)
struct MatcherParams {
  std::string algorithm = "sgbm";  // sgbm | bm
  int min_disparity = 0;
  int num_disparities = 96;  // multiple of 16
  int block_size = 5;        // odd; BM: >= 5
  int p1 = 0, p2 = 0;        // SGBM smoothness; 0: 8 / 32 x channels x block_size^2 (OpenCV's sample)
  int disp12_max_diff = 1;
  int pre_filter_cap = 31;
  int uniqueness_ratio = 10;
  int speckle_window_size = 100;
  int speckle_range = 2;  // in disparity pixels (OpenCV multiplies by 16 internally)
  std::string mode = "sgbm";  // sgbm | hh | sgbm_3way | hh4
  int texture_threshold = 10;  // BM only
  // Left-right check on two full matches: the right view's own disparity map (the pair mirrored)
  // must agree within this many px at x - d, else the pixel is unknown. Removes the foreground's
  // disparity smeared over the occluded band beside an object, which OpenCV's internal
  // disp12_max_diff check leaves where the background has little texture. < 0: off.
  double lr_tolerance = 1.0;
};

// Throws std::invalid_argument naming the parameter for a value OpenCV would reject.
void check(const MatcherParams& p);

class DisparityMatcher {
 public:
  explicit DisparityMatcher(const MatcherParams& p);
  // `left` and `right`: rectified 8-bit grey views of equal size. CV_32F pixels, NaN where the
  // matcher found none.
  cv::Mat compute(const cv::Mat& left, const cv::Mat& right);

 private:
  cv::Mat match(const cv::Mat& left, const cv::Mat& right);  // CV_32F, NaN unknown
  MatcherParams params_;
  cv::Ptr<cv::StereoMatcher> matcher_;
};

// ---- averaging over M frames ([Stereo-RT100] §4.2: "the disparity map is averaged over a
// specified M frames"), unknown pixels left out of each pixel's mean.
class DisparityAverager {
 public:
  // frames >= 1; a pixel is reported when at least min_valid of the frames held it.
  DisparityAverager(int frames, int min_valid);
  // Adds a frame (a new size restarts the window) and returns the mean of the last `frames`.
  cv::Mat add(const cv::Mat& disparity);
  int size() const { return int(window_.size()); }

 private:
  int frames_, min_valid_;
  std::deque<cv::Mat> window_;
  cv::Mat sum_, count_;  // CV_64F sum and CV_32S count of the frames in the window
};

// ---- ground removal on the v-disparity map ([Stereo-RT100] eqs. 5–6 after Labayrade 2002)
// The v-disparity map: one row per image row, one column per integer disparity, CV_32S counts.
cv::Mat v_disparity(const cv::Mat& disparity, int max_disparity);

struct GroundLineParams {
  int max_disparity = 0;      // columns of the v-disparity map; 0: the map's largest disparity
  int min_cell_count = 3;     // v-disparity cells with fewer pixels are not line evidence
  int iterations = 300;       // RANSAC draws over the cells
  double inlier_distance = 1.0;  // px of disparity for a cell to support a line
  double min_support = 0.2;   // share of the valid pixels on the line for it to be the ground
  std::uint64_t seed = 1;
};

struct GroundLine {
  bool found = false;
  double p1 = 0, p2 = 0;   // d = p1 * y + p2
  double support = 0;      // share of the valid pixels within inlier_distance of the line
  double rms = 0;          // px, of the pixels refined on
  std::string why;         // when not found
};

// RANSAC over the v-disparity cells weighted by their counts, then least squares over every pixel
// within inlier_distance of the best line (sub-pixel disparities, not the cells' integers).
GroundLine fit_ground_line(const cv::Mat& disparity, const GroundLineParams& p);

// A copy of `disparity` with every pixel within `threshold` px of the line set to NaN; also every
// pixel below it by more (beneath the table: reflections, mismatches) when drop_below.
cv::Mat remove_ground(const cv::Mat& disparity, const GroundLine& line, double threshold, bool drop_below = true);

// ---- opening ([Stereo-RT100] §4.2: OpenCV's, an ellipse of axes 3 and 5)
// The valid pixels' mask opened with a `width` x `height` element; pixels it removes become NaN.
cv::Mat open_disparity(const cv::Mat& disparity, int width, int height, int shape = cv::MORPH_ELLIPSE, int iterations = 1);

// ---- region growing ([Stereo-RT100] §4.2: 8-neighbourhood, threshold 2, size filter)
struct Region {
  cv::Rect box;
  int area = 0;
  double mean_disparity = 0;
  bool touches_border = false;
  cv::Mat mask;  // CV_8U, image size, 255 on the region
};

struct RegionParams {
  double threshold = 2.0;  // a neighbour joins when its disparity differs by less than this
  int min_area = 150;      // smaller regions are dropped
  bool eight_connected = true;
};

// Regions, largest first. Each pixel belongs to the region of a neighbour it differs from by less
// than `threshold` (pixel to pixel, as the paper grows, not to the region's mean).
std::vector<Region> grow_regions(const cv::Mat& disparity, const RegionParams& p);

// Share of valid pixels in a disparity map.
double valid_fraction(const cv::Mat& disparity);

}  // namespace graspflow::stereo
