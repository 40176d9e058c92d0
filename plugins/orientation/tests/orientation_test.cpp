// The [UR10e-binpick] §3.6/§3.7 algorithm on synthetic screws with a known pose.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include "orientation.hpp"
#include "synthetic_screw.hpp"

namespace graspflow::test {
namespace {

namespace ori = graspflow::orientation;

ori::Line line_at(double angle_deg, double length = 50, cv::Point2d mid = {100, 100}) {
  const cv::Point2d h(std::cos(angle_deg * CV_PI / 180) * length / 2, std::sin(angle_deg * CV_PI / 180) * length / 2);
  return {mid - h, mid + h};
}

// The paper's set-up: a 50 mm screw, 0.5 m away, f = 1200 px, so 120 px long; eq. 4.2 gives 84 px.
ori::OrientationParams screw_params() {
  ori::OrientationParams p;
  p.hough.min_length_px = ori::min_line_length_px_from_focal(0.05, 1200, 0.5);
  return p;
}

TEST(MinLineLength, Eq42AgainstAHandComputation) {
  // 2.2 um pitch behind a 12 mm lens: PixelSize = 2.2e-6 / 12e-3 = 1.8333e-4 rad per pixel.
  const double pixel = ori::pixel_size_from_pitch(2.2e-6, 0.012);
  EXPECT_NEAR(pixel, 1.8333333e-4, 1e-10);
  // 0.7 * 0.05 / (1.8333e-4 * 0.5) = 0.035 / 9.16667e-5 = 381.818 px
  EXPECT_NEAR(ori::min_line_length_px(0.05, pixel, 0.5), 381.818, 1e-3);
  // The same from the focal length in pixels, f_px = 0.012 / 2.2e-6 = 5454.5: 0.7 * 5454.5 * 0.05 / 0.5.
  EXPECT_NEAR(ori::min_line_length_px_from_focal(0.05, 0.012 / 2.2e-6, 0.5), 381.818, 1e-3);
  EXPECT_NEAR(ori::min_line_length_px_from_focal(0.05, 1200, 0.5), 84.0, 1e-9);
  EXPECT_NEAR(ori::min_line_length_px(0.05, 1.0 / 1200, 0.5, 1.0), 120.0, 1e-9) << "factor 1: the whole length";
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(ori::min_line_length_px(nan, pixel, 0.5), std::invalid_argument);
  EXPECT_THROW(ori::min_line_length_px(0.05, 0, 0.5), std::invalid_argument);
  EXPECT_THROW(ori::min_line_length_px(0.05, pixel, -1), std::invalid_argument);
  EXPECT_THROW(ori::min_line_length_px_from_focal(0.05, nan, 0.5), std::invalid_argument);
}

TEST(AxialStatistics, MedianAcrossThePlusMinus90Wrap) {
  // Unwrapped to 88, 89, 91: the median is 89 (a plain median of -89, 88, 89 would say 88).
  EXPECT_NEAR(ori::median_angle(std::vector<double>{88, -89, 89}), 89, 1e-9);
  EXPECT_NEAR(ori::median_angle(std::vector<double>{-85, 85, 90}), 90, 1e-9);
  EXPECT_NEAR(std::abs(ori::median_angle(std::vector<double>{-88, 88, 89, -89})), 90, 1e-9) << "even count: 89.5, 90.5";
  EXPECT_NEAR(ori::median_angle(std::vector<double>{10, 12, 11, 170}), 10.5, 1e-9) << "170 = -10";
  EXPECT_NEAR(ori::median_angle(std::vector<double>{-30, 150, 330}), -30, 1e-9);
  EXPECT_TRUE(std::isnan(ori::median_angle(std::vector<double>{})));
  EXPECT_NEAR(ori::circular_mean_axis_deg({line_at(89), line_at(-89)}), 90, 1e-9);
  EXPECT_DOUBLE_EQ(ori::wrap_axis_deg(-90), 90);
  EXPECT_DOUBLE_EQ(ori::wrap_dir_deg(-180), 180);
  EXPECT_DOUBLE_EQ(ori::axis_diff_deg(89, -89), -2);
  EXPECT_NEAR(line_at(135).angle_deg(), -45, 1e-9);
}

TEST(AxialStatistics, OutliersOffTheDominantDirectionAreRemoved) {
  std::vector<ori::Line> lines = {line_at(29), line_at(30), line_at(31), line_at(30.5), line_at(29.5),
                                  line_at(80, 60), line_at(-60, 60), line_at(45)};
  const auto kept = ori::remove_outlier_lines(lines, 10);
  ASSERT_EQ(kept.size(), 5u);
  for (const auto& l : kept) EXPECT_LT(std::abs(l.angle_deg() - 30), 1.01);
  EXPECT_NEAR(ori::median_angle(kept), 30, 1e-9);
  // Around the wrap, and many short outliers against a few long lines: length decides.
  lines = {line_at(89, 90), line_at(-89, 90), line_at(88, 90)};
  for (int i = 0; i < 6; ++i) lines.push_back(line_at(5 * i, 10));
  const auto wrap = ori::remove_outlier_lines(lines, 10);
  ASSERT_EQ(wrap.size(), 3u);
  EXPECT_NEAR(ori::median_angle(wrap), 89, 1e-9);
  EXPECT_TRUE(ori::remove_outlier_lines({}, 10).empty());
}

TEST(Orientation, AngleErrorAndHeadTailOnScrewsEvery15Degrees) {
  const auto p = screw_params();
  const ori::HeadTailParams ht;
  cv::RNG rng(7);
  double sum = 0, worst = 0, off_axis = 0, along = 0;
  int n = 0, heads_right = 0;
  std::printf("  angle | axis error, deg (2 positions) | head error, deg | confidence\n");
  for (int a = 0; a < 360; a += 15) {
    double row_err[2] = {0, 0}, head_err = 0, conf = 0;
    for (int k = 0; k < 2; ++k) {
      Screw s;
      s.head_deg = a;
      s.centre = {rng.uniform(90.0, 230.0), rng.uniform(90.0, 230.0)};
      cv::Mat img = bin_image();
      const cv::Rect2d box = draw_screw(img, s);
      add_noise(img, 6, a * 2 + k);
      const auto o = ori::estimate_orientation(img, box, p);
      ASSERT_TRUE(o.found) << "angle " << a;
      const double err = std::abs(ori::axis_diff_deg(o.axis.angle_deg, a));
      row_err[k] = err;
      sum += err, ++n, worst = std::max(worst, err);
      // §3.6's picking point: the centre of the thread lines, on the axis.
      // Across the axis it is exact; along it, it is the middle of the flank lines Hough kept.
      off_axis = std::max(off_axis, std::abs((o.axis.picking_point - s.shank_centre()).dot(s.n())));
      along = std::max(along, std::abs((o.axis.picking_point - s.shank_centre()).dot(s.u())));
      EXPECT_NEAR(o.axis.across_px, 2 * s.shank_half_width, 3.5) << "a degree off widens the band by 1.4 px";
      const auto h = ori::head_tail(img, box, o.axis.angle_deg, ht);
      ASSERT_TRUE(h.known) << "angle " << a;
      const double herr = std::abs(ori::wrap_dir_deg(h.head_deg - a));
      if (herr < 90) ++heads_right;
      EXPECT_LT(herr, 90) << "head at " << a << " found at " << h.head_deg << " (" << h.head_count << " vs "
                          << h.tail_count << " lines)";
      EXPECT_GT(h.confidence, 0.0);
      head_err = std::max(head_err, herr);
      conf += h.confidence / 2;
    }
    std::printf("  %5d | %6.2f %6.2f                  | %6.2f          | %.2f\n", a, row_err[0], row_err[1], head_err, conf);
  }
  const double mean = sum / n;
  std::printf("  mean axis error %.3f deg, worst %.3f deg; picking point off the axis <= %.2f px, along it <= %.2f px "
              "from the shank's middle; head right %d/%d\n",
              mean, worst, off_axis, along, heads_right, n);
  EXPECT_LT(mean, 1.5);
  EXPECT_LT(worst, 3.0);
  EXPECT_LT(off_axis, 1.5);
  EXPECT_LT(along, 12.0) << "a tenth of the screw";
  EXPECT_EQ(heads_right, n);
}

TEST(Orientation, EdgePixelCountAgreesWithLineCount) {
  ori::HeadTailParams edges;
  edges.mode = ori::CountMode::EdgePixels;
  for (int a = 0; a < 360; a += 45) {
    Screw s;
    s.head_deg = a + 7;
    s.centre = {160, 160};
    cv::Mat img = bin_image();
    const cv::Rect2d box = draw_screw(img, s);
    add_noise(img, 6, a);
    const auto h = ori::head_tail(img, box, s.head_deg + 180, edges);  // handed the axis reversed
    ASSERT_TRUE(h.known);
    EXPECT_LT(std::abs(ori::wrap_dir_deg(h.head_deg - s.head_deg)), 1e-3) << a;
  }
}

TEST(Orientation, PickingPointFromTheBoxCentreIsOnTheAxis) {
  auto p = screw_params();
  p.picking = ori::PickingPoint::BoxCentre;
  Screw s;
  s.head_deg = 40;
  s.centre = {160, 150};
  cv::Mat img = bin_image();
  const cv::Rect2d box = draw_screw(img, s);
  const auto o = ori::estimate_orientation(img, box, p);
  ASSERT_TRUE(o.found);
  const cv::Point2d bc(box.x + box.width / 2, box.y + box.height / 2);
  EXPECT_LT(std::abs((o.axis.picking_point - s.centre).dot(s.n())), 1.0) << "on the axis";
  EXPECT_LT(std::abs((o.axis.picking_point - bc).dot(s.u())), 0.05) << "at the box centre's foot";
  EXPECT_NEAR(o.axis.along_px, std::hypot(box.width, box.height), 0.15 * box.width) << "close to the diagonal";
}

TEST(Orientation, BadInputsGiveNoLinesNeverACrash) {
  const auto p = screw_params();
  Screw s;
  s.head_deg = 20;
  s.centre = {160, 160};
  cv::Mat img = bin_image();
  const cv::Rect2d box = draw_screw(img, s);
  EXPECT_FALSE(ori::estimate_orientation(cv::Mat(), box, p).found) << "empty image";
  EXPECT_FALSE(ori::estimate_orientation(img, cv::Rect2d(400, 400, 50, 50), p).found) << "box outside";
  EXPECT_FALSE(ori::estimate_orientation(img, cv::Rect2d(10, 10, 0, 0), p).found) << "empty box";
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(ori::estimate_orientation(img, cv::Rect2d(nan, 10, 50, 50), p).found) << "NaN box";
  EXPECT_FALSE(ori::estimate_orientation(img, cv::Rect2d(5, 5, 60, 60), p).found) << "no lines: bare bin";
  EXPECT_FALSE(ori::head_tail(img, cv::Rect2d(5, 5, 60, 60), 0, ori::HeadTailParams{}).known) << "0 = 0 lines";
  EXPECT_FALSE(ori::head_tail(img, box, nan, ori::HeadTailParams{}).known);
  EXPECT_TRUE(ori::lines_in_box(cv::Mat(), cv::RotatedRect(), ori::CannyParams{}, ori::HoughParams{}).empty());
  // A screw running over the image's right edge: the box is clipped, the visible shank still gives the angle.
  Screw edge;
  edge.head_deg = 180;
  edge.centre = {300, 100};
  cv::Mat cut = bin_image();
  const cv::Rect2d over = draw_screw(cut, edge);
  ASSERT_GT(over.x + over.width, cut.cols);
  auto q = p;
  q.hough.min_length_px = 40;
  const auto o = ori::estimate_orientation(cut, over, q);
  ASSERT_TRUE(o.found);
  EXPECT_LT(std::abs(ori::axis_diff_deg(o.axis.angle_deg, 0)), 1.5);
  // A colour image is converted.
  cv::Mat bgr;
  cv::cvtColor(img, bgr, cv::COLOR_GRAY2BGR);
  EXPECT_TRUE(ori::estimate_orientation(bgr, box, p).found);
  EXPECT_THROW(ori::estimate_orientation(cv::Mat(50, 50, CV_32FC1, cv::Scalar(0)), cv::Rect2d(0, 0, 50, 50), p),
               std::invalid_argument);
}

TEST(Orientation, EqualHalvesAreUnknown) {
  // A plain bar, symmetric about its middle: as many edge pixels on both sides.
  cv::Mat img = bin_image();
  cv::rectangle(img, cv::Rect(100, 150, 121, 15), cv::Scalar(200), cv::FILLED);
  ori::HeadTailParams p;
  p.mode = ori::CountMode::EdgePixels;
  const auto h = ori::head_tail(img, cv::Rect2d(96, 146, 129, 23), 0, p);
  EXPECT_FALSE(h.known);
  EXPECT_EQ(h.confidence, 0.0);
  EXPECT_EQ(h.head_deg, 0.0) << "the axis angle stays";
}

TEST(Orientation, RotatedBoxKeepsOnlyEdgesInside) {
  Screw s;
  s.head_deg = 30;
  s.centre = {160, 160};
  cv::Mat img = bin_image();
  draw_screw(img, s);
  ori::HoughParams h;
  h.min_length_px = 84;
  const cv::RotatedRect around(cv::Point2f(s.centre), cv::Size2f(130, 34), 30);
  const auto inside = ori::lines_in_box(img, around, ori::CannyParams{}, h);
  ASSERT_FALSE(inside.empty());
  EXPECT_LT(std::abs(ori::median_angle(inside) - 30), 1.5);
  const cv::RotatedRect beside(cv::Point2f(60, 270), cv::Size2f(130, 34), 30);
  EXPECT_TRUE(ori::lines_in_box(img, beside, ori::CannyParams{}, h).empty());
}

// A bar whose outline steps out by 2 px and breaks for 4 px a little past its middle (a screw's shank
// where its thread starts), at several angles: no single segment reaches 84 px, so without
// join_gap_px there is no line; with it the pieces are one line along the bar; pieces further apart
// than join_gap_px are not joined.
TEST(Orientation, CollinearPiecesAreJoinedIntoOneLine) {
  for (const double deg : {0.0, 17.0, -40.0, 90.0}) {
    cv::Mat img = bin_image();
    const cv::Point2d c(160, 160), u(std::cos(deg * M_PI / 180), std::sin(deg * M_PI / 180)), n(-u.y, u.x);
    const auto at = [&](double t, double w) { return cv::Point(cvRound(c.x + t * u.x + w * n.x), cvRound(c.y + t * u.y + w * n.y)); };
    const auto bar = [&](double t0, double t1, double w) {
      std::vector<cv::Point> q{at(t0, -w), at(t1, -w), at(t1, w), at(t0, w)};
      cv::fillConvexPoly(img, q, cv::Scalar(200));
    };
    bar(-60, 8, 6);   // the plain shank, 68 px
    bar(12, 60, 8);   // the thread, 2 px wider, after a 4 px gap
    ori::HoughParams h;
    h.min_length_px = 84;  // 0.7 of the 120 px part
    const cv::Rect2d box(cv::boundingRect(std::vector<cv::Point>{at(-66, -14), at(66, -14), at(66, 14), at(-66, 14)}));
    EXPECT_TRUE(ori::lines_in_box(img, box, ori::CannyParams{}, h).empty()) << deg;
    h.join_gap_px = 8;
    const auto lines = ori::lines_in_box(img, box, ori::CannyParams{}, h);
    ASSERT_FALSE(lines.empty()) << deg;
    for (const auto& l : lines) {
      EXPECT_GE(l.length(), 84.0) << deg;
      EXPECT_LT(std::abs(ori::axis_diff_deg(l.angle_deg(), deg)), 1.5) << deg;
    }
    // Pieces 20 px apart, wider than join_gap_px, stay apart.
    img = bin_image();
    bar(-60, 0, 6);
    bar(20, 60, 8);
    EXPECT_TRUE(ori::lines_in_box(img, box, ori::CannyParams{}, h).empty()) << deg;
  }
}

// A screw under another part (a lighter-like bar across its middle): inside the screw's box the
// bar's long edges are longer than what is left of the screw's flanks, so §3.6's strongest
// direction is the bar's. box_fit_deg takes the direction that fits the box's shape instead, or
// none. The box cannot tell its two diagonals apart: a bar along the other diagonal (a screw at
// 50°, the bar at -50°) fits as well, so the poses here are not such. (cv::HoughLinesP samples the edge pixels at random: which short flank pieces it returns
// varies, so the counts below are over six poses.)
TEST(Orientation, AnotherPartsEdgeThatDoesNotFitTheBoxIsPassedOver) {
  ASSERT_NEAR(ori::box_axis_deg(cv::Rect2d(0, 0, 100, 24), 24), 0.0, 1e-9);
  ASSERT_NEAR(ori::box_axis_deg(cv::Rect2d(0, 0, 90, 90), 20), 45.0, 1e-9);
  EXPECT_TRUE(std::isnan(ori::box_axis_deg(cv::Rect2d(), 10)));
  int bar_strongest = 0, fitted_right = 0, poses = 0;
  for (const double deg : {25.0, -20.0, 160.0, 5.0, -65.0, 110.0}) {
    ++poses;
    Screw s;
    s.head_deg = deg;
    s.centre = {160, 160};
    cv::Mat img = bin_image();
    const cv::Rect2d box = draw_screw(img, s);
    // The bar: 200 x 56 px, its long axis 80° off the screw's, over the screw's middle.
    const cv::RotatedRect bar(cv::Point2f(160, 160), cv::Size2f(200, 56), float(deg + 80));
    cv::Point2f corners[4];
    bar.points(corners);
    std::vector<cv::Point> q(corners, corners + 4);
    cv::fillConvexPoly(img, q, cv::Scalar(120), cv::LINE_AA);
    add_noise(img, 3, int(deg) + 100);
    const auto off_bar = [&](const ori::Orientation& o) { return std::abs(ori::axis_diff_deg(o.axis.angle_deg, deg + 80)); };
    ori::OrientationParams p;
    p.hough.min_length_px = 24;
    const auto strongest = ori::estimate_orientation(img, box, p);
    if (strongest.found && off_bar(strongest) < 3) ++bar_strongest;
    p.box_fit_deg = 10;
    p.part_width_px = 2 * s.head_half_width;
    p.fit_box = box;
    const auto fitted = ori::estimate_orientation(img, box, p);
    if (fitted.found) {
      EXPECT_GT(off_bar(fitted), 20) << deg << ": the bar's direction does not fit the box";
      if (std::abs(ori::axis_diff_deg(fitted.axis.angle_deg, deg)) < 2) ++fitted_right;
    }
    // With the screw's flanks too short as well, nothing fits: no angle rather than the bar's.
    p.hough.min_length_px = 60;
    const auto none = ori::estimate_orientation(img, box, p);
    EXPECT_FALSE(none.found) << deg << ": found " << none.axis.angle_deg;
  }
  std::printf("the bar's edge the strongest direction in %d of %d poses; with box_fit_deg the screw's axis in %d\n",
              bar_strongest, poses, fitted_right);
  EXPECT_GE(bar_strongest, poses - 1) << "the premise: the bar's edge wins without the fit";
  EXPECT_GE(fitted_right, poses - 2);
}

}  // namespace
}  // namespace graspflow::test
