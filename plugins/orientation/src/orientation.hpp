// orientation: the orientation and head/tail algorithm of [UR10e-binpick] as pure functions on
// cv::Mat, shared by the plugin's nodes, its tests and later tools.
//
//   §3.6 "Orientation estimation": inside the detector's box, Canny edges, then probabilistic
//        Hough lines at least MinimumLength long (eq. 4.2, §4.2), outliers removed, the angle =
//        the median of the remaining lines' angles; the picking point = the centre of the lines.
//   §3.7 "Second Stage Orientation": the box split in two halves along the axis; the half with
//        more lines is the tail (the thread), the other the head.
//
// Conventions: image pixels, x right, y down; an angle is measured from +x towards +y (clockwise
// on screen), as cv::RotatedRect's. A line has no direction, so line and axis angles live in
// (-90, 90]; a head direction (tail -> head) in (-180, 180].
#pragma once

#include <opencv2/core.hpp>
#include <vector>

namespace graspflow::orientation {

// ---- eq. 4.2: the shortest Hough line accepted -----------------------------------------------
//
// [UR10e-binpick] eq. 4.2: MinimumLength = 0.7 * ObjectLength / (PixelSize * Distance), "the 70
// percent of the expected length in pixels of the object". With a metric pixel pitch the formula
// is not dimensionally a pixel count (m / (m * m)); it is the pinhole projection only when
// PixelSize is the pixel's *angular* size, pitch / focal length (rad per pixel, the pixel's
// footprint per metre of distance). This function implements eq. 4.2 exactly with that meaning.
// For the paper's camera (§3.1: IDS UI-5480CP, 2560 x 1920, Kowa 12 mm lens; the pitch is not
// stated there, take 2.2 um for the example) PixelSize = 2.2e-6 / 0.012 = 1.83e-4 rad, and a 50 mm
// screw at 0.5 m gives 0.7 * 0.05 / (1.83e-4 * 0.5) = 382 px.
// Throws std::invalid_argument unless every argument is finite and positive.
double min_line_length_px(double object_length_m, double pixel_size_rad, double distance_m, double factor = 0.7);

// PixelSize of eq. 4.2 from the data-sheet values: pixel pitch / focal length (both metres).
double pixel_size_from_pitch(double pixel_pitch_m, double focal_length_m);

// The same bound from a CameraModel's focal length in pixels: factor * f_px * L / Z. The two are
// one formula: f_px = focal_length / pitch = 1 / PixelSize (§3.2: a_u = f * k_u, k_u = 1 / pixel size).
double min_line_length_px_from_focal(double object_length_m, double focal_px, double distance_m, double factor = 0.7);

// ---- lines ------------------------------------------------------------------------------------

struct Line {
  cv::Point2d a, b;
  double length() const;
  double angle_deg() const;  // (-90, 90]
  cv::Point2d mid() const { return (a + b) * 0.5; }
};

struct CannyParams {
  double low = 50, high = 150;  // hysteresis thresholds (cv::Canny)
  int aperture = 3;             // Sobel aperture: 3, 5 or 7
  int blur_kernel = 3;          // Gaussian pre-blur against sensor noise; <= 1: none
  // A 3-channel image's edges from the channel with the strongest gradient (cv::Canny on colour)
  // instead of from its grey: a red part on a blue bin can have the bin's grey.
  bool colour = false;
};

struct HoughParams {
  double rho_px = 1;
  double theta_deg = 0.5;
  int threshold = 30;          // accumulator votes
  double min_length_px = 30;   // eq. 4.2 for the orientation; short for head/tail
  double max_line_gap_px = 2;  // cv::HoughLinesP maxLineGap; wider gaps join thread texture into false lines
  // Refit each segment's angle to the edge pixels within 1 px of it (least squares): the Hough
  // segment's endpoints are whole pixels, which over a short line is a degree or more.
  bool refine = true;
  // > 0: collinear segments (within 4°, both ends within 3 px of one line) whose gap along it is at most this
  // are joined into one before the length check: a screw's outline is broken where its thread
  // starts, and each piece alone can be shorter than eq. 4.2 asks. 0: each segment on its own.
  double join_gap_px = 0;
};

// Edges of `gray` (CV_8UC1; CV_8UC3 is converted as BGR) inside `box` (clipped to the image).
cv::Mat edges_in_box(const cv::Mat& gray, const cv::Rect2d& box, const CannyParams& canny, cv::Rect* roi = nullptr);

// Hough lines of the edges inside `box`, in full-image coordinates. A box wholly outside the
// image, or an empty image, gives no lines. The rotated form keeps only edges inside the
// rotated rectangle.
std::vector<Line> lines_in_box(const cv::Mat& gray, const cv::Rect2d& box, const CannyParams& canny,
                               const HoughParams& hough);
std::vector<Line> lines_in_box(const cv::Mat& gray, const cv::RotatedRect& box, const CannyParams& canny,
                               const HoughParams& hough);

// ---- statistics of undirected angles (mod 180) ---------------------------------------------
// Line angles are axial data: 89° and -89° are 2° apart. They are averaged on the doubled angle
// (the circle of 2a), where axial data become ordinary directions.

double wrap_axis_deg(double a);  // to (-90, 90]
double wrap_dir_deg(double a);   // to (-180, 180]
double axis_diff_deg(double a, double b);  // signed a - b mod 180, in (-90, 90]
// Length-weighted doubled-angle mean of the lines' angles; NaN for no lines.
double circular_mean_axis_deg(const std::vector<Line>& lines);

// The lines within `threshold_deg` of the dominant direction. The dominant direction is the
// candidate (each line's own angle) with the most line length within the threshold (robust where
// a plain mean would be dragged by many outliers), refined as the doubled-angle mean of those
// lines; the threshold is then applied again around the refined direction.
std::vector<Line> remove_outlier_lines(const std::vector<Line>& lines, double threshold_deg = 10.0);

// Median of axial angles: each is unwrapped to within ±90° of their doubled-angle mean, the
// ordinary median is taken (the mean of the middle two for an even count), and wrapped to
// (-90, 90]. NaN for no angles.
double median_angle(const std::vector<double>& angles_deg);
double median_angle(const std::vector<Line>& lines);

// ---- axis and picking point (§3.6) ----------------------------------------------------------

enum class PickingPoint {
  Lines,      // §3.6's second approach, the one the paper prefers: the centre of the thread lines
  BoxCentre,  // §3.6's first approach: the detector's box centre (here projected onto the axis)
};

struct Axis {
  cv::Point2d picking_point;  // on the axis
  double angle_deg = 0;       // (-90, 90]
  double along_px = 0;        // the box's chord through the picking point along the axis
  double across_px = 0;       // the object's width across the axis (at least 1)
};

// The axis at `angle_deg`. Along it, the picking point is the length-weighted centre of the lines'
// midpoints (§3.6: "the center of the lines that represent the thread"). Across it, Hough often
// keeps only one flank of a shank, whose midpoint lies half a width off the axis; so where edge
// pixels are given, the axis runs midway between the 5th and 95th percentile of the across offsets
// of the edge pixels beside the lines (within the inner 80 % of their along-extent, and within a quarter of their
// mean length of them, or `part_width_px` where that is more), and across_px is that band's width. Without edge
// pixels the lines alone decide. `lines` must not be empty.
Axis axis_and_picking_point(const std::vector<Line>& lines, double angle_deg, const cv::Rect2d& box,
                            PickingPoint mode = PickingPoint::Lines, const std::vector<cv::Point>& edge_px = {},
                            double part_width_px = 0);

// The axis angle, folded to [0, 90] degrees, of a straight part `part_width_px` wide whose
// axis-aligned box is `box`: a part of length l at angle t has the box l|cos t| + w|sin t| by
// l|sin t| + w|cos t|, so for a long part the box less its width on each side is the axis's
// own extent, atan2(h - w, w_box - w). NaN for an empty box.
double box_axis_deg(const cv::Rect2d& box, double part_width_px);

struct OrientationParams {
  CannyParams canny;
  HoughParams hough;  // min_length_px from eq. 4.2
  double outlier_deg = 10;
  PickingPoint picking = PickingPoint::Lines;
  // > 0: the lines' direction must fit the box (box_axis_deg of fit_box, the detector's box, and
  // part_width_px, within this many degrees, folded to [0, 90]). A part lying under another has
  // the other's long edge inside its box, often longer than its own visible lines; that direction
  // rarely fits the box's shape. Then the next-strongest direction is tried (up to 3); none
  // fits: no angle. 0: the strongest direction, as [UR10e-binpick] §3.6.
  double box_fit_deg = 0;
  // The part's widest extent across its axis, px: for box_fit_deg, and the reach of the across
  // band of axis_and_picking_point (0: a quarter of the lines' length only).
  double part_width_px = 0;
  cv::Rect2d fit_box;  // empty: the box searched
};

struct Orientation {
  bool found = false;  // false: no line survived (angle and axis meaningless)
  int lines = 0;       // Hough lines found
  int inliers = 0;     // after remove_outlier_lines
  int unfit = 0;       // directions left out for not fitting the box (box_fit_deg)
  Axis axis;
};

// The whole §3.6 chain for one box.
Orientation estimate_orientation(const cv::Mat& gray, const cv::Rect2d& box, const OrientationParams& p);

// ---- head or tail (§3.7) -----------------------------------------------------------------------

enum class CountMode { Lines, EdgePixels };

struct HeadTailParams {
  CannyParams canny;
  HoughParams hough{1, 1, 5, 6, 2, false};  // short lines: one thread flank each
  CountMode mode = CountMode::Lines;
};

struct HeadTail {
  bool known = false;       // false: no lines/edges, or both halves equal
  double head_deg = 0;      // direction tail -> head, (-180, 180]; the axis angle when unknown
  double confidence = 0;    // 1 - fewer / more: 0 equal halves, 1 nothing in the head half
  int head_count = 0, tail_count = 0;
};

// Splits `box` (clipped to the image) through its centre, across the axis at `axis_deg`, and counts
// lines (by their midpoints) or edge pixels on either side; the side with more is the tail.
HeadTail head_tail(const cv::Mat& gray, const cv::Rect2d& box, double axis_deg, const HeadTailParams& p);

// `box` grown by `margin_px` on each side and clipped to an image of `size` (as it is for
// margin_px <= 0 or an empty box).
inline cv::Rect2d grown_box(const cv::Rect2d& box, double margin_px, cv::Size size) {
  if (!(margin_px > 0) || !(box.area() > 0)) return box;
  return cv::Rect2d(box.x - margin_px, box.y - margin_px, box.width + 2 * margin_px, box.height + 2 * margin_px) &
         cv::Rect2d(0, 0, size.width, size.height);
}

// Which way a part's head is told: §3.7's rule (the half with fewer lines; screws), the half with
// more lines, or the darker / brighter end (head_by_shade).
enum class HeadRule { FewerLines, MoreLines, Darker, Brighter };

// The head of the oriented part `part` in `box` by `rule`: head_tail on `edge_image` (turned 180°
// for MoreLines), or head_by_shade on `grey`.
HeadTail head_of(const cv::Mat& edge_image, const cv::Mat& grey, const cv::Rect2d& box, const cv::RotatedRect& part,
                 HeadRule rule, const HeadTailParams& p, double end_fraction = 0.15, double min_difference = 8);

// The head of a part whose ends differ in shade, not in texture (a pen's dark cap, a lighter's metal
// top): the mean grey of each end of the part, `end_fraction` of the chord of `box` through
// part.center along part.angle, within part.size.height / 4 of the axis (the central half of the
// part's width, at least 2 px either side); the head is
// the darker end (or the brighter with head_darker false). Unknown when the ends differ by less
// than `min_difference` grey levels; confidence = the difference / 255. A colour image is taken as
// BGR.
HeadTail head_by_shade(const cv::Mat& image, const cv::Rect2d& box, const cv::RotatedRect& part, bool head_darker,
                       double end_fraction = 0.15, double min_difference = 8);

}  // namespace graspflow::orientation
