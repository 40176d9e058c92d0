#include "orientation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <opencv2/imgproc.hpp>
#include "graspflow/math.hpp"
#include "graspflow/types/detections.hpp"

namespace graspflow::orientation {
namespace {


void require_positive(double v, const char* what) {
  if (!std::isfinite(v) || v <= 0)
    throw std::invalid_argument(std::string(what) + " must be a finite positive number, got " + std::to_string(v));
}

cv::Mat to_gray(const cv::Mat& img) {
  if (img.type() == CV_8UC1) return img;
  cv::Mat g;
  if (img.type() == CV_8UC3) cv::cvtColor(img, g, cv::COLOR_BGR2GRAY);
  else if (img.type() == CV_8UC4) cv::cvtColor(img, g, cv::COLOR_BGRA2GRAY);
  else throw std::invalid_argument("orientation: needs an 8-bit image, got " + cv::typeToString(img.type()));
  return g;
}

cv::Rect clip_to_image(const cv::Rect2d& box, cv::Size size) {
  if (!(std::isfinite(box.x) && std::isfinite(box.y) && std::isfinite(box.width) && std::isfinite(box.height)))
    return {};
  const double x0 = std::max(0.0, std::floor(box.x)), y0 = std::max(0.0, std::floor(box.y));
  const double x1 = std::min<double>(size.width, std::ceil(box.x + box.width));
  const double y1 = std::min<double>(size.height, std::ceil(box.y + box.height));
  if (x1 <= x0 || y1 <= y0) return {};
  return {static_cast<int>(x0), static_cast<int>(y0), static_cast<int>(x1 - x0), static_cast<int>(y1 - y0)};
}

// Least-squares direction of the edge pixels within 1 px of the segment (and within its extent):
// whole-pixel Hough endpoints would otherwise limit the angle to about atan(1/length).
Line refine_line(const Line& l, const std::vector<cv::Point>& edge_px) {
  const cv::Point2d d = l.b - l.a;
  const double len = std::hypot(d.x, d.y);
  if (len < 2) return l;
  const cv::Point2d u = d / len, n(-u.y, u.x);
  std::vector<cv::Point2f> support;
  for (const auto& p : edge_px) {
    const cv::Point2d q = cv::Point2d(p) - l.a;
    const double t = q.dot(u);
    if (t >= -1 && t <= len + 1 && std::abs(q.dot(n)) <= 1.0) support.emplace_back(static_cast<float>(p.x), static_cast<float>(p.y));
  }
  if (support.size() < 3) return l;
  cv::Vec4f fit;
  cv::fitLine(support, fit, cv::DIST_L2, 0, 0.01, 0.01);
  cv::Point2d v(fit[0], fit[1]);
  if (v.dot(u) < 0) v = -v;
  const cv::Point2d c(fit[2], fit[3]);
  // Keep the segment's extent, on the fitted line.
  const double ta = (l.a - c).dot(v), tb = (l.b - c).dot(v);
  return Line{c + v * ta, c + v * tb};
}

// Segments on one line (within 4° of the longest of them, both ends within 3 px of its line) joined where their gap along
// it is at most `gap`; each result spans its pieces' extent on the longest piece's line.
std::vector<Line> join_collinear(std::vector<Line> segs, double gap) {
  std::sort(segs.begin(), segs.end(), [](const Line& a, const Line& b) { return a.length() > b.length(); });
  std::vector<bool> used(segs.size(), false);
  std::vector<Line> out;
  for (std::size_t i = 0; i < segs.size(); ++i) {
    if (used[i]) continue;
    used[i] = true;
    const Line& s = segs[i];
    const double len = s.length();
    if (len < 1e-9) continue;
    const cv::Point2d u = (s.b - s.a) / len, n(-u.y, u.x);
    double lo = 0, hi = len;
    for (bool grew = true; grew;) {
      grew = false;
      for (std::size_t j = i + 1; j < segs.size(); ++j) {
        if (used[j]) continue;
        const Line& t = segs[j];
        if (std::abs(axis_diff_deg(t.angle_deg(), s.angle_deg())) > 4.0) continue;
        if (std::abs((t.a - s.a).dot(n)) > 3.0 || std::abs((t.b - s.a).dot(n)) > 3.0) continue;
        double t0 = (t.a - s.a).dot(u), t1 = (t.b - s.a).dot(u);
        if (t0 > t1) std::swap(t0, t1);
        if (t0 > hi + gap || t1 < lo - gap) continue;
        lo = std::min(lo, t0);
        hi = std::max(hi, t1);
        used[j] = true;
        grew = true;
      }
    }
    out.push_back(Line{s.a + u * lo, s.a + u * hi});
  }
  return out;
}

std::vector<Line> hough(const cv::Mat& edges, const cv::Point& offset, const HoughParams& h) {
  std::vector<cv::Vec4i> raw;
  if (cv::countNonZero(edges) == 0) return {};
  // cv::HoughLinesP compares max(|dx|, |dy|) with minLineLength, not the length: a 96 px line at
  // 45° has |dx| = 68. It is asked for every line that can be long enough (|dx| or |dy| at least
  // min / sqrt 2), and the Euclidean length of eq. 4.2 is applied below.
  const double min_len = std::max(0.0, h.min_length_px);
  const bool join = h.join_gap_px > 0;
  // Joined pieces may each be short: a quarter of the length is asked of them.
  cv::HoughLinesP(edges, raw, std::max(0.1, h.rho_px), std::max(0.01, h.theta_deg) * kDeg, std::max(1, h.threshold),
                  std::floor((join ? min_len / 4 : min_len) / std::sqrt(2.0)), std::max(0.0, h.max_line_gap_px));
  std::vector<cv::Point> px;
  if (h.refine) {
    cv::findNonZero(edges, px);
    for (auto& p : px) p += offset;
  }
  std::vector<Line> segs;
  segs.reserve(raw.size());
  for (const auto& r : raw)
    segs.push_back(Line{cv::Point2d(r[0] + offset.x, r[1] + offset.y), cv::Point2d(r[2] + offset.x, r[3] + offset.y)});
  if (join) segs = join_collinear(std::move(segs), h.join_gap_px);
  std::vector<Line> out;
  out.reserve(segs.size());
  for (const auto& l : segs) {
    if (l.length() + 1e-9 < min_len) continue;
    out.push_back(h.refine ? refine_line(l, px) : l);
  }
  return out;
}

}  // namespace

// ---- eq. 4.2 -----------------------------------------------------------------------------

double min_line_length_px(double object_length_m, double pixel_size_rad, double distance_m, double factor) {
  require_positive(object_length_m, "object length");
  require_positive(pixel_size_rad, "pixel size");
  require_positive(distance_m, "distance");
  require_positive(factor, "length factor");
  return factor * object_length_m / (pixel_size_rad * distance_m);  // eq. 4.2 as printed
}

double pixel_size_from_pitch(double pixel_pitch_m, double focal_length_m) {
  require_positive(pixel_pitch_m, "pixel pitch");
  require_positive(focal_length_m, "focal length");
  return pixel_pitch_m / focal_length_m;
}

double min_line_length_px_from_focal(double object_length_m, double focal_px, double distance_m, double factor) {
  require_positive(focal_px, "focal length (px)");
  return min_line_length_px(object_length_m, 1.0 / focal_px, distance_m, factor);
}

// ---- lines --------------------------------------------------------------------------------

double Line::length() const { return std::hypot(b.x - a.x, b.y - a.y); }
double Line::angle_deg() const { return wrap_axis_deg(std::atan2(b.y - a.y, b.x - a.x) / kDeg); }

cv::Mat edges_in_box(const cv::Mat& image, const cv::Rect2d& box, const CannyParams& canny, cv::Rect* roi_out) {
  cv::Rect roi;
  cv::Mat edges;
  if (!image.empty()) roi = clip_to_image(box, image.size());
  if (roi_out) *roi_out = roi;
  if (roi.area() == 0) return edges;
  cv::Mat patch = canny.colour && image.type() == CV_8UC3 ? image(roi).clone() : to_gray(image(roi));
  // The blur sees only the box: what lies outside belongs to other parts in a bin.
  if (canny.blur_kernel > 1) {
    const int k = canny.blur_kernel | 1;
    cv::GaussianBlur(patch, patch, cv::Size(k, k), 0, 0, cv::BORDER_REPLICATE);
  }
  const int aperture = canny.aperture == 5 || canny.aperture == 7 ? canny.aperture : 3;
  cv::Canny(patch, edges, canny.low, canny.high, aperture, true);
  return edges;
}

std::vector<Line> lines_in_box(const cv::Mat& gray, const cv::Rect2d& box, const CannyParams& canny, const HoughParams& h) {
  cv::Rect roi;
  const cv::Mat edges = edges_in_box(gray, box, canny, &roi);
  if (edges.empty()) return {};
  return hough(edges, roi.tl(), h);
}

std::vector<Line> lines_in_box(const cv::Mat& gray, const cv::RotatedRect& box, const CannyParams& canny, const HoughParams& h) {
  if (!(box.size.width > 0 && box.size.height > 0)) return {};
  cv::Rect roi;
  cv::Mat edges = edges_in_box(gray, cv::Rect2d(box.boundingRect2f()), canny, &roi);
  if (edges.empty()) return {};
  cv::Point2f corners[4];
  box.points(corners);
  std::vector<cv::Point> poly;
  for (const auto& c : corners) poly.emplace_back(cvRound(c.x) - roi.x, cvRound(c.y) - roi.y);
  cv::Mat inside(edges.size(), CV_8UC1, cv::Scalar(0));
  cv::fillConvexPoly(inside, poly, cv::Scalar(255));
  edges &= inside;
  return hough(edges, roi.tl(), h);
}

// ---- axial statistics -------------------------------------------------------------------------

double wrap_axis_deg(double a) {
  double r = std::fmod(a, 180.0);
  if (r <= -90) r += 180;
  else if (r > 90) r -= 180;
  return r;
}

double wrap_dir_deg(double a) {
  double r = std::fmod(a, 360.0);
  if (r <= -180) r += 360;
  else if (r > 180) r -= 360;
  return r;
}

double axis_diff_deg(double a, double b) { return wrap_axis_deg(a - b); }

namespace {
double doubled_mean(const std::vector<double>& angles, const std::vector<double>& weights) {
  double s = 0, c = 0;
  for (std::size_t i = 0; i < angles.size(); ++i) {
    s += weights[i] * std::sin(2 * angles[i] * kDeg);
    c += weights[i] * std::cos(2 * angles[i] * kDeg);
  }
  if (s == 0 && c == 0) return std::numeric_limits<double>::quiet_NaN();
  return wrap_axis_deg(std::atan2(s, c) / kDeg / 2);
}
}  // namespace

double circular_mean_axis_deg(const std::vector<Line>& lines) {
  std::vector<double> a, w;
  for (const auto& l : lines) {
    a.push_back(l.angle_deg());
    w.push_back(l.length());
  }
  return doubled_mean(a, w);
}

std::vector<Line> remove_outlier_lines(const std::vector<Line>& lines, double threshold_deg) {
  if (lines.empty() || !(threshold_deg >= 0)) return {};
  std::vector<double> angle(lines.size()), weight(lines.size());
  for (std::size_t i = 0; i < lines.size(); ++i) {
    angle[i] = lines[i].angle_deg();
    weight[i] = lines[i].length();
  }
  // Mode search: the line whose angle gathers the most line length within the threshold.
  std::size_t best = 0;
  double best_support = -1;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    double support = 0;
    for (std::size_t j = 0; j < lines.size(); ++j)
      if (std::abs(axis_diff_deg(angle[j], angle[i])) <= threshold_deg) support += weight[j];
    if (support > best_support) best_support = support, best = i;
  }
  auto within = [&](double centre) {
    std::vector<double> a, w;
    for (std::size_t j = 0; j < lines.size(); ++j)
      if (std::abs(axis_diff_deg(angle[j], centre)) <= threshold_deg) a.push_back(angle[j]), w.push_back(weight[j]);
    return std::make_pair(a, w);
  };
  const auto [a0, w0] = within(angle[best]);
  double centre = doubled_mean(a0, w0);
  if (!std::isfinite(centre)) centre = angle[best];
  std::vector<Line> kept;
  for (std::size_t j = 0; j < lines.size(); ++j)
    if (std::abs(axis_diff_deg(angle[j], centre)) <= threshold_deg) kept.push_back(lines[j]);
  return kept;
}

double median_angle(const std::vector<double>& angles_deg) {
  if (angles_deg.empty()) return std::numeric_limits<double>::quiet_NaN();
  double ref = doubled_mean(angles_deg, std::vector<double>(angles_deg.size(), 1.0));
  if (!std::isfinite(ref)) ref = wrap_axis_deg(angles_deg.front());  // perfectly spread: any reference
  std::vector<double> u;
  u.reserve(angles_deg.size());
  for (double a : angles_deg) u.push_back(ref + axis_diff_deg(a, ref));
  std::sort(u.begin(), u.end());
  const std::size_t n = u.size();
  const double m = n % 2 ? u[n / 2] : 0.5 * (u[n / 2 - 1] + u[n / 2]);
  return wrap_axis_deg(m);
}

double median_angle(const std::vector<Line>& lines) {
  std::vector<double> a;
  a.reserve(lines.size());
  for (const auto& l : lines) a.push_back(l.angle_deg());
  return median_angle(a);
}

// ---- axis and picking point -----------------------------------------------------------------

Axis axis_and_picking_point(const std::vector<Line>& lines, double angle_deg, const cv::Rect2d& box, PickingPoint mode,
                            const std::vector<cv::Point>& edge_px, double part_width_px) {
  if (lines.empty()) throw std::invalid_argument("axis_and_picking_point: no lines");
  Axis ax;
  ax.angle_deg = wrap_axis_deg(angle_deg);
  const cv::Point2d u(std::cos(ax.angle_deg * kDeg), std::sin(ax.angle_deg * kDeg)), n(-u.y, u.x);
  // §3.6: "the center of the lines that represent the thread": length-weighted midpoints.
  cv::Point2d c(0, 0);
  double w = 0;
  for (const auto& l : lines) {
    c += l.mid() * l.length();
    w += l.length();
  }
  c = w > 0 ? c * (1.0 / w) : lines.front().mid();
  double t_lo = std::numeric_limits<double>::infinity(), t_hi = -t_lo, s_lo = t_lo, s_hi = -t_lo;
  for (const auto& l : lines)
    for (const auto& p : {l.a, l.b}) {
      t_lo = std::min(t_lo, (p - c).dot(u)), t_hi = std::max(t_hi, (p - c).dot(u));
      s_lo = std::min(s_lo, (p - c).dot(n)), s_hi = std::max(s_hi, (p - c).dot(n));
    }
  // Across: the band of edge pixels beside the lines (both flanks even where Hough kept one).
  // The inner 80 % of the lines' extent: the end faces (a screw's head) lie across the axis.
  const double margin = 0.1 * (t_hi - t_lo);
  std::vector<double> across;
  // The other flank lies a part's width away: a wide part (the lighter) kept by one flank line
  // would otherwise have its axis on that flank, and its ends the flank's one shade.
  const double reach = std::max(0.25 * w / static_cast<double>(lines.size()), part_width_px);
  for (const auto& p : edge_px) {
    const cv::Point2d q = cv::Point2d(p) - c;
    const double t = q.dot(u), s = q.dot(n);
    if (t >= t_lo + margin && t <= t_hi - margin && s >= s_lo - reach && s <= s_hi + reach) across.push_back(s);
  }
  if (across.size() >= 10) {
    std::sort(across.begin(), across.end());
    // 5th/95th percentiles: a digitised diagonal flank spreads its edge pixels over ±0.7 px;
    // its extremes would widen the band by 1.4 px a side.
    const std::size_t k = across.size() * 5 / 100;
    const double lo = across[k], hi = across[across.size() - 1 - k];
    c += n * (0.5 * (lo + hi));
    ax.across_px = std::max(1.0, hi - lo);
  } else {
    c += n * (0.5 * (s_lo + s_hi));
    ax.across_px = std::max(1.0, s_hi - s_lo);
  }
  if (mode == PickingPoint::BoxCentre) {
    const cv::Point2d bc(box.x + box.width / 2, box.y + box.height / 2);
    c += u * (bc - c).dot(u);  // the box centre's foot on the axis
  }
  ax.picking_point = c;
  const auto [t0, t1] = box_chord(box, c, u);
  ax.along_px = t1 > t0 ? t1 - t0 : 0;
  return ax;
}

double box_axis_deg(const cv::Rect2d& box, double part_width_px) {
  if (!(box.width > 0 && box.height > 0)) return std::numeric_limits<double>::quiet_NaN();
  const double w = std::max(0.0, part_width_px);
  return std::atan2(std::max(0.0, box.height - w), std::max(0.0, box.width - w)) / kDeg;
}

Orientation estimate_orientation(const cv::Mat& gray, const cv::Rect2d& box, const OrientationParams& p) {
  Orientation o;
  cv::Rect roi;
  const cv::Mat edges = edges_in_box(gray, box, p.canny, &roi);
  if (edges.empty()) return o;
  std::vector<Line> lines = hough(edges, roi.tl(), p.hough);
  o.lines = static_cast<int>(lines.size());
  const bool fit = p.box_fit_deg > 0;
  const double expected = fit ? box_axis_deg(p.fit_box.area() > 0 ? p.fit_box : box, p.part_width_px) : 0;
  constexpr int kDirections = 3;
  for (int tries = 0; tries < (fit ? kDirections : 1) && !lines.empty(); ++tries) {
    const auto kept = remove_outlier_lines(lines, p.outlier_deg);
    if (kept.empty()) break;
    const double angle = median_angle(kept);
    if (fit && std::isfinite(expected) && std::abs(std::abs(angle) - expected) > p.box_fit_deg) {
      ++o.unfit;
      // The next direction from the lines outside this one's threshold.
      std::vector<Line> rest;
      for (const Line& l : lines)
        if (std::abs(axis_diff_deg(l.angle_deg(), angle)) > p.outlier_deg) rest.push_back(l);
      lines = std::move(rest);
      continue;
    }
    o.inliers = static_cast<int>(kept.size());
    o.found = true;
    std::vector<cv::Point> px;
    cv::findNonZero(edges, px);
    for (auto& q : px) q += roi.tl();
    o.axis = axis_and_picking_point(kept, angle, box, p.picking, px, p.part_width_px);
    return o;
  }
  return o;
}

// ---- head / tail ------------------------------------------------------------------------------

HeadTail head_tail(const cv::Mat& gray, const cv::Rect2d& box, double axis_deg, const HeadTailParams& p) {
  HeadTail r;
  r.head_deg = wrap_axis_deg(axis_deg);
  if (!std::isfinite(axis_deg)) return r;
  cv::Rect roi;
  const cv::Mat edges = edges_in_box(gray, box, p.canny, &roi);
  if (edges.empty()) return r;
  // §3.7 divides the box in two halves: the split goes through the (clipped) box's centre, in
  // pixel-centre coordinates (pixel i covers i - 0.5 .. i + 0.5), so equal halves hold equal pixels.
  const cv::Point2d centre(roi.x + (roi.width - 1) / 2.0, roi.y + (roi.height - 1) / 2.0);
  const cv::Point2d u(std::cos(r.head_deg * kDeg), std::sin(r.head_deg * kDeg));
  int plus = 0, minus = 0;
  auto count = [&](const cv::Point2d& q) {
    const double s = (q - centre).dot(u);
    if (s > 0) ++plus;
    else if (s < 0) ++minus;
  };
  if (p.mode == CountMode::Lines) {
    for (const auto& l : hough(edges, roi.tl(), p.hough)) count(l.mid());
  } else {
    std::vector<cv::Point> px;
    if (cv::countNonZero(edges) > 0) cv::findNonZero(edges, px);
    for (const auto& q : px) count(cv::Point2d(q.x + roi.x, q.y + roi.y));
  }
  if (plus == minus) return r;  // no lines, or no preference: unknown
  r.known = true;
  // The half with more lines is the tail (the thread), so the head lies towards the other.
  const bool head_plus = plus < minus;
  r.head_deg = wrap_dir_deg(head_plus ? r.head_deg : r.head_deg + 180);
  r.head_count = head_plus ? plus : minus;
  r.tail_count = head_plus ? minus : plus;
  r.confidence = 1.0 - static_cast<double>(r.head_count) / static_cast<double>(r.tail_count);
  return r;
}

HeadTail head_by_shade(const cv::Mat& image, const cv::Rect2d& box, const cv::RotatedRect& part, bool head_darker,
                       double end_fraction, double min_difference) {
  HeadTail r;
  r.head_deg = wrap_axis_deg(part.angle);
  if (image.empty() || !std::isfinite(part.angle) || !(part.size.area() > 0)) return r;
  const cv::Mat gray = to_gray(image);
  const cv::Point2d c(part.center), u(std::cos(r.head_deg * kDeg), std::sin(r.head_deg * kDeg)), n(-u.y, u.x);
  const cv::Rect roi = clip_to_image(box, gray.size());
  if (roi.area() == 0) return r;
  const auto [t0, t1] = box_chord(cv::Rect2d(roi), c, u);
  if (!(t1 > t0)) return r;
  const double end = std::clamp(end_fraction, 0.01, 0.5) * (t1 - t0);
  // The central half of the part's width: its across extent can take in a neighbour's edge.
  const double half_width = std::max(2.0, part.size.height / 4.0);
  double sum[2] = {0, 0};
  int count[2] = {0, 0};
  for (int y = roi.y; y < roi.y + roi.height; ++y) {
    const uchar* row = gray.ptr<uchar>(y);
    for (int x = roi.x; x < roi.x + roi.width; ++x) {
      const cv::Point2d q = cv::Point2d(x, y) - c;
      if (std::abs(q.dot(n)) > half_width) continue;
      const double t = q.dot(u);
      const int side = t >= t1 - end ? 1 : t <= t0 + end ? 0 : -1;  // 1: the end along +u
      if (side < 0) continue;
      sum[side] += row[x];
      ++count[side];
    }
  }
  if (count[0] == 0 || count[1] == 0) return r;
  const double plus = sum[1] / count[1], minus = sum[0] / count[0];
  if (std::abs(plus - minus) < min_difference) return r;
  r.known = true;
  const bool head_plus = head_darker ? plus < minus : plus > minus;
  r.head_deg = wrap_dir_deg(head_plus ? r.head_deg : r.head_deg + 180);
  r.confidence = std::abs(plus - minus) / 255.0;
  return r;
}

HeadTail head_of(const cv::Mat& edge_image, const cv::Mat& grey, const cv::Rect2d& box, const cv::RotatedRect& part,
                 HeadRule rule, const HeadTailParams& p, double end_fraction, double min_difference) {
  if (rule == HeadRule::Darker || rule == HeadRule::Brighter)
    return head_by_shade(grey, box, part, rule == HeadRule::Darker, end_fraction, min_difference);
  HeadTail h = head_tail(edge_image, box, part.angle, p);
  if (h.known && rule == HeadRule::MoreLines) h.head_deg = wrap_dir_deg(h.head_deg + 180);
  return h;
}

}  // namespace graspflow::orientation
