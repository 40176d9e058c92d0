#include "stereo.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <opencv2/calib3d.hpp>
#include <set>
#include <stdexcept>

#include "atomic_file.hpp"

namespace graspflow::calibration {

namespace {

std::string size_text(cv::Size s) { return std::to_string(s.width) + "x" + std::to_string(s.height); }

// The distortion model flags stereoCalibrate needs to use every coefficient it is given.
int model_flags(const cv::Mat& d1, const cv::Mat& d2) {
  const std::size_t n = std::max(d1.total(), d2.total());
  int flags = 0;
  if (n >= 8) flags |= cv::CALIB_RATIONAL_MODEL;
  if (n >= 12) flags |= cv::CALIB_THIN_PRISM_MODEL;
  if (n >= 14) flags |= cv::CALIB_TILTED_MODEL;
  return flags;
}

// One camera: the given intrinsics (checked against the images), or Zhang's method on every one
// of its images with the board. `rejected` gets the views left out as outliers.
CameraCalibration camera_of(const char* side, const std::vector<BoardImage>& images, cv::Size size, const Board& board,
                            const std::optional<CameraCalibration>& given, const IntrinsicsOptions& o,
                            std::optional<Intrinsics>& own, std::set<std::string>& rejected) {
  if (given) {
    if (given->image_size != size)
      throw std::invalid_argument(std::string("the ") + side + " intrinsics are for " + size_text(given->image_size) +
                                  " images, the " + side + " images are " + size_text(size));
    return *given;
  }
  std::vector<View> views;
  for (const BoardImage& im : images)
    if (im.points) {
      const bool partial = board.pattern == Board::Pattern::Charuco;
      views.push_back({im.name, im.points->image, partial ? im.points->object : std::vector<cv::Point3f>{}});
    }
  try {
    own = calibrate_intrinsics(views, size, board, o);
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string(side) + " camera: " + e.what());
  }
  for (const ViewResidual& v : own->views)
    if (v.rejected) rejected.insert(v.name);
  CameraCalibration c;
  c.image_size = size;
  c.K = own->K;
  c.dist = own->dist;
  c.rms = own->rms;
  return c;
}

double point_line_distance(const cv::Point2f& p, const cv::Vec3f& l) {
  // computeCorrespondEpilines normalises its lines to a^2 + b^2 = 1.
  return std::abs(l[0] * p.x + l[1] * p.y + l[2]);
}

}  // namespace

std::optional<StereoPair> match_pair(const BoardImage& left, const BoardImage& right) {
  if (!left.points || !right.points) return std::nullopt;
  std::map<int, std::size_t> in_right;
  for (std::size_t j = 0; j < right.points->ids.size(); ++j) in_right[right.points->ids[j]] = j;
  StereoPair p{left.name, right.name, {}, {}, {}};
  for (std::size_t i = 0; i < left.points->ids.size(); ++i) {
    const auto it = in_right.find(left.points->ids[i]);
    if (it == in_right.end()) continue;
    p.object.push_back(left.points->object[i]);
    p.left.push_back(left.points->image[i]);
    p.right.push_back(right.points->image[it->second]);
  }
  if (static_cast<int>(p.object.size()) < kMinCharucoCorners) return std::nullopt;
  return p;
}

double rotation_angle_deg(const cv::Mat& R) {
  cv::Mat r;
  cv::Rodrigues(R, r);
  return cv::norm(r) * 180.0 / CV_PI;
}

cv::Mat left_T_right(const cv::Mat& R, const cv::Mat& T) {
  cv::Mat m = cv::Mat::eye(4, 4, CV_64F);
  const cv::Mat Rt = R.t();
  Rt.copyTo(m(cv::Rect(0, 0, 3, 3)));
  const cv::Mat t = -Rt * T.reshape(1, 3);
  t.copyTo(m(cv::Rect(3, 0, 1, 3)));
  return m;
}

EpipolarError epipolar_error(const StereoCalibration& c, const std::vector<StereoPair>& pairs) {
  EpipolarError e;
  double sum = 0;
  auto add = [&](double d) {
    sum += d;
    e.max = std::max(e.max, d);
    ++e.points;
  };
  // More iterations than undistortPoints' default 5: wide-angle corners converge slowly.
  const cv::TermCriteria iterations{cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 50, 1e-10};
  for (const StereoPair& p : pairs) {
    std::vector<cv::Point2f> l, r;
    if (c.rectified()) {
      cv::undistortPoints(p.left, l, c.K_left, c.dist_left, c.R1, c.P1, iterations);
      cv::undistortPoints(p.right, r, c.K_right, c.dist_right, c.R2, c.P2, iterations);
      for (std::size_t i = 0; i < l.size(); ++i) add(std::abs(l[i].y - r[i].y));
      continue;
    }
    cv::undistortPoints(p.left, l, c.K_left, c.dist_left, cv::noArray(), c.K_left, iterations);
    cv::undistortPoints(p.right, r, c.K_right, c.dist_right, cv::noArray(), c.K_right, iterations);
    std::vector<cv::Vec3f> lines_in_right, lines_in_left;
    cv::computeCorrespondEpilines(l, 1, c.F, lines_in_right);
    cv::computeCorrespondEpilines(r, 2, c.F, lines_in_left);
    for (std::size_t i = 0; i < l.size(); ++i) {
      add(point_line_distance(r[i], lines_in_right[i]));
      add(point_line_distance(l[i], lines_in_left[i]));
    }
  }
  if (e.points > 0) e.mean = sum / e.points;
  return e;
}

void check_pair_counts(std::size_t left, std::size_t right) {
  if (left != right)
    throw std::invalid_argument(std::to_string(left) + " left images and " + std::to_string(right) +
                                " right images: the pairs are taken by position, so the counts must be equal");
}

StereoResult calibrate_stereo(const std::vector<BoardImage>& left, const std::vector<BoardImage>& right,
                              cv::Size left_size, cv::Size right_size, const Board& board, const StereoOptions& o) {
  check_pair_counts(left.size(), right.size());
  StereoResult r;
  auto skip = [&](const std::string& why) {
    r.skipped.push_back(why);
    if (o.on_skipped) o.on_skipped(why);
  };
  // Pairs without the board first: they are said even when a camera then cannot be calibrated.
  std::vector<std::size_t> both;
  for (std::size_t i = 0; i < left.size(); ++i) {
    if (left[i].points && right[i].points)
      both.push_back(i);
    else
      skip(left[i].name + " + " + right[i].name + ": no " + board.describe() + " found in " +
           (!left[i].points ? left[i].name : right[i].name));
  }
  std::set<std::string> rejected;
  const CameraCalibration cl =
      camera_of("left", left, left_size, board, o.left_intrinsics, o.intrinsics, r.left, rejected);
  const CameraCalibration cr =
      camera_of("right", right, right_size, board, o.right_intrinsics, o.intrinsics, r.right, rejected);
  for (const std::optional<Intrinsics>* own : {&r.left, &r.right})
    if (*own)
      for (const std::string& w : (*own)->warnings)
        r.notes.push_back((own == &r.left ? "left camera: " : "right camera: ") + w);

  for (const std::size_t i : both) {
    const std::string pair = left[i].name + " + " + right[i].name;
    if (rejected.count(left[i].name) || rejected.count(right[i].name)) {
      const std::string& bad = rejected.count(left[i].name) ? left[i].name : right[i].name;
      skip(pair + ": " + bad + " was left out of its camera's calibration (an outlier view)");
    } else if (std::optional<StereoPair> p = match_pair(left[i], right[i])) {
      r.pairs.push_back(std::move(*p));
    } else {
      skip(pair + ": fewer than " + std::to_string(kMinCharucoCorners) + " board corners seen in both");
    }
  }
  if (static_cast<int>(r.pairs.size()) < o.min_pairs)
    throw std::runtime_error(std::to_string(r.pairs.size()) + " image pairs with the board in both images; at least " +
                             std::to_string(o.min_pairs) + " are needed");

  std::vector<std::vector<cv::Point3f>> object;
  std::vector<std::vector<cv::Point2f>> pl, pr;
  for (const StereoPair& p : r.pairs) object.push_back(p.object), pl.push_back(p.left), pr.push_back(p.right);
  StereoCalibration& c = r.calibration;
  c.left_size = left_size;
  c.right_size = right_size;
  c.K_left = cl.K.clone();
  c.dist_left = cl.dist.clone();
  c.K_right = cr.K.clone();
  c.dist_right = cr.dist.clone();
  const int model = model_flags(c.dist_left, c.dist_right);
  const cv::TermCriteria criteria{cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 200, 1e-10};
  // The image size only seeds intrinsics stereoCalibrate would compute itself; here they are
  // fixed or refined from a guess, so the left size serves for cameras of different sizes too.
  r.rms_fixed = c.rms = cv::stereoCalibrate(object, pl, pr, c.K_left, c.dist_left, c.K_right, c.dist_right, left_size,
                                            c.R, c.T, c.E, c.F, cv::CALIB_FIX_INTRINSIC | model, criteria);
  r.refined = o.refine_intrinsics && !o.left_intrinsics && !o.right_intrinsics;
  if (o.refine_intrinsics && !r.refined)
    r.notes.push_back("intrinsics kept as given (stereoCalibrate refines both cameras or neither)");
  if (r.refined)
    c.rms = cv::stereoCalibrate(object, pl, pr, c.K_left, c.dist_left, c.K_right, c.dist_right, left_size, c.R, c.T,
                                c.E, c.F, cv::CALIB_USE_INTRINSIC_GUESS | model, criteria);
  c.T = c.T.reshape(1, 3);
  c.left_T_right = left_T_right(c.R, c.T);
  c.baseline = cv::norm(c.T);
  r.rotation_deg = rotation_angle_deg(c.R);
  c.board = board.describe();
  c.views = static_cast<int>(r.pairs.size());
  c.date = utc_now_iso8601();

  if (left_size == right_size) {
    // alpha 0: the rectified images show only valid pixels (no black borders), the usual choice
    // for matching.
    cv::stereoRectify(c.K_left, c.dist_left, c.K_right, c.dist_right, left_size, c.R, c.T, c.R1, c.R2, c.P1, c.P2, c.Q,
                      cv::CALIB_ZERO_DISPARITY, 0);
  } else {
    r.notes.push_back("the images differ in size (left " + size_text(left_size) + ", right " + size_text(right_size) +
                      "): no rectification; the epipolar error is the distance to the epipolar lines");
  }
  const EpipolarError all = epipolar_error(c, r.pairs);
  c.epipolar_error_mean = all.mean;
  c.epipolar_error_max = all.max;
  for (const StereoPair& p : r.pairs) r.pair_errors.push_back(epipolar_error(c, {p}));
  return r;
}

void write_stereo_calibration(const StereoCalibration& c, const std::string& path) {
  if (c.K_left.empty() || c.K_right.empty() || c.R.empty() || c.T.empty())
    throw std::runtime_error(path + ": nothing to write (no cameras or extrinsics)");
  write_atomically(path, [&](const std::string& tmp) {
    try {
      // The extension decides FileStorage's format unless told: the temporary file is ".tmp".
      cv::FileStorage f(tmp, cv::FileStorage::WRITE | cv::FileStorage::FORMAT_YAML);
      if (!f.isOpened()) throw std::runtime_error(path + ": cannot be written");
      f << "image_width_left" << c.left_size.width << "image_height_left" << c.left_size.height;
      f << "image_width_right" << c.right_size.width << "image_height_right" << c.right_size.height;
      f << "camera_matrix_left" << c.K_left << "distortion_left" << c.dist_left;
      f << "camera_matrix_right" << c.K_right << "distortion_right" << c.dist_right;
      f << "R" << c.R << "T" << c.T << "E" << c.E << "F" << c.F;
      f << "rms" << c.rms << "epipolar_error_mean" << c.epipolar_error_mean << "epipolar_error_max"
        << c.epipolar_error_max;
      f << "baseline" << c.baseline << "board" << c.board << "views" << c.views << "calibration_time" << c.date;
      f << "left_T_right" << (c.left_T_right.empty() ? left_T_right(c.R, c.T) : c.left_T_right);
      if (c.rectified()) f << "R1" << c.R1 << "R2" << c.R2 << "P1" << c.P1 << "P2" << c.P2 << "Q" << c.Q;
      f.release();
    } catch (const cv::Exception& e) {
      throw std::runtime_error(path + ": cannot be written (" + e.err + ")");
    }
  });
}

}  // namespace graspflow::calibration
