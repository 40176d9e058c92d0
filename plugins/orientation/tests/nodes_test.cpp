// canny_hough_orientation and head_tail through the node harness (the library the CLI loads).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "graspflow/testing.hpp"
#include "graspflow/types/detections.hpp"
#include "graspflow/types/image.hpp"
#include "orientation.hpp"
#include "synthetic_screw.hpp"

namespace graspflow::test {
namespace {

namespace ori = graspflow::orientation;

CameraModel camera() {
  CameraModel c;
  c.width = c.height = 320;
  c.fx = c.fy = 1200;  // a 50 mm screw at 0.5 m is 120 px
  c.cx = c.cy = 160;
  return c;
}

Image image(const cv::Mat& m, bool with_camera = true) {
  Image i;
  i.mat = m;
  i.encoding = "mono8";
  i.frame_id = "wrist";
  if (with_camera) i.camera = camera();
  return i;
}

Detection detection(const cv::Rect2d& box, const std::string& label = "screw") {
  Detection d;
  d.class_id = 3;
  d.label = label;
  d.score = 0.9;
  d.box = box;
  return d;
}

// Two screws (head at 30° and at -120°) and a box on the bare bin.
struct Scene {
  Screw a, b;
  Image img;
  Detections dets;
};

Scene scene() {
  Scene s;
  s.a.head_deg = 30;
  s.a.centre = {90, 90};
  s.b.head_deg = -120;
  s.b.centre = {220, 210};
  cv::Mat m = bin_image();
  s.dets.items = {detection(draw_screw(m, s.a)), detection(draw_screw(m, s.b)), detection({10, 250, 60, 60}, "ghost")};
  add_noise(m, 6, 1);
  s.img = image(m);
  s.dets.frame_id = "wrist";
  return s;
}

double metric_sum(const RunResult& r, const std::string& name, long* count = nullptr) {
  for (const auto& [key, m] : r.report.metrics)
    if (key.find(name) != std::string::npos) {
      if (count) *count = static_cast<long>(m.count);
      return m.sum;
    }
  return std::nan("");
}

bool logged(const testing::NodeRunner& n, const std::string& what) {
  for (const auto& l : n.logs())
    if (l.message.find(what) != std::string::npos) return true;
  return false;
}

TEST(OrientationNodes, AngleThenHeadThroughBothNodes) {
  const Scene s = scene();
  testing::NodeRunner orient("canny_hough_orientation", {GRASPFLOW_PLUGIN_DIR});
  orient.params("{object_length_m: 0.05, distance_m: 0.5}").push<Image>("image", s.img, 5).push<Detections>("detections", s.dets, 5);
  const auto r = orient.run();
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(orient.outputs("detections").size(), 1u);
  const Detections oriented = orient.outputs("detections")[0].get<Detections>();
  ASSERT_EQ(oriented.items.size(), 3u);
  EXPECT_EQ(oriented.frame_id, "wrist");
  EXPECT_EQ(orient.outputs("detections")[0].timestamp(), 5);
  EXPECT_EQ(oriented.items[0].label, "screw");
  EXPECT_EQ(oriented.items[0].class_id, 3);
  EXPECT_EQ(oriented.items[0].score, 0.9);
  EXPECT_LT(std::abs(ori::axis_diff_deg(oriented.items[0].rotated.angle, 30)), 2.5);
  EXPECT_LT(std::abs(ori::axis_diff_deg(oriented.items[1].rotated.angle, -120)), 2.5);
  EXPECT_LT(std::abs((cv::Point2d(oriented.items[0].rotated.center) - s.a.shank_centre()).dot(s.a.n())), 1.5);
  EXPECT_LT(cv::norm(cv::Point2d(oriented.items[0].rotated.center) - s.a.shank_centre()), 12.0);
  EXPECT_NEAR(oriented.items[0].rotated.size.height, 14.0f, 2.5f) << "the shank's width";
  EXPECT_EQ(oriented.items[2].rotated.size.area(), 0.0f) << "no lines: kept, orientation unknown";
  EXPECT_EQ(oriented.items[2].label, "ghost");
  EXPECT_TRUE(logged(orient, "detection 2 ('ghost'): no lines of at least 84 px"));
  long count = 0;
  EXPECT_EQ(metric_sum(r, "orientation_found", &count), 2.0);
  EXPECT_EQ(count, 3);

  testing::NodeRunner head("head_tail", {GRASPFLOW_PLUGIN_DIR});
  head.push<Image>("image", s.img, 5).push<Detections>("detections", oriented, 5);
  const auto h = head.run();
  ASSERT_TRUE(h.ok) << h.error;
  const Detections headed = head.outputs("detections").at(0).get<Detections>();
  const auto conf = head.outputs("confidence").at(0).get<std::vector<double>>();
  ASSERT_EQ(headed.items.size(), 3u);
  ASSERT_EQ(conf.size(), 3u);
  EXPECT_LT(std::abs(ori::wrap_dir_deg(headed.items[0].rotated.angle - 30)), 2.5);
  EXPECT_LT(std::abs(ori::wrap_dir_deg(headed.items[1].rotated.angle + 120)), 2.5);
  EXPECT_GT(conf[0], 0.0);
  EXPECT_GT(conf[1], 0.0);
  EXPECT_EQ(conf[2], 0.0);
  EXPECT_EQ(headed.items[0].score, 0.9) << "score untouched: the confidence is its own output";
  EXPECT_EQ(metric_sum(h, "head_tail_known"), 2.0);
}

// The sim cell's red lighter on its blue bin: both grey 83 (BT.601). From the grey there is no
// edge; colour_edges finds the long sides. box_margin_px: a box exactly on the part's outline
// keeps its long sides only when grown; per-class lengths set eq. 4.2's bound; head_busier turns
// the head of the labels it names (the half with more lines is their head).
TEST(OrientationNodes, ColourEdgesMarginsClassLengthsAndBusierHeads) {
  cv::Mat m(320, 320, CV_8UC3, cv::Scalar(140, 89, 51));                       // BGR: the bin
  cv::rectangle(m, cv::Rect(60, 150, 200, 24), cv::Scalar(25, 25, 217), cv::FILLED);  // the lighter's body
  for (int x = 240; x < 260; x += 4) cv::line(m, {x, 150}, {x, 173}, cv::Scalar(190, 190, 190), 2);  // its metal top
  Image img = image(m);
  img.encoding = "bgr8";
  Detections dets;
  dets.items = {detection({60, 150, 200, 24}, "lighter")};
  dets.items[0].class_id = 1;
  auto orient = [&](const std::string& params) {
    testing::NodeRunner n("canny_hough_orientation", {GRASPFLOW_PLUGIN_DIR});
    n.params(params).push<Image>("image", img, 1).push<Detections>("detections", dets, 1);
    const auto r = n.run();
    EXPECT_TRUE(r.ok) << r.error;
    return n.outputs("detections").at(0).get<Detections>();
  };
  // 0.7 * 50 mm at 0.5 m with f 1200: 84 px; the box's own outline is cut by it without a margin.
  const std::string base = "{object_length_m: 0.05, distance_m: 0.5";
  EXPECT_EQ(orient(base + ", box_margin_px: 4}").items[0].rotated.size.area(), 0.0f) << "grey: no edge";
  EXPECT_EQ(orient(base + ", colour_edges: true}").items[0].rotated.size.area(), 0.0f) << "no margin";
  const Detections found = orient(base + ", colour_edges: true, box_margin_px: 4}");
  ASSERT_GT(found.items[0].rotated.size.area(), 0.0f);
  EXPECT_LT(std::abs(ori::axis_diff_deg(found.items[0].rotated.angle, 0)), 1.0);
  // Class 1's length 0.3 m: eq. 4.2 asks 504 px, longer than the part: no orientation.
  EXPECT_EQ(orient(base + ", colour_edges: true, box_margin_px: 4, object_lengths_m: [0.05, 0.3]}").items[0].rotated.size.area(),
            0.0f);
  // The head: the paper's rule says the busier half (the metal top, +x) is the tail.
  auto head = [&](const std::string& params) {
    testing::NodeRunner n("head_tail", {GRASPFLOW_PLUGIN_DIR});
    n.params(params).push<Image>("image", img, 1).push<Detections>("detections", found, 1);
    EXPECT_TRUE(n.run().ok);
    return n.outputs("detections").at(0).get<Detections>().items[0].rotated.angle;
  };
  EXPECT_LT(std::abs(ori::wrap_dir_deg(head("{colour_edges: true}") - 180)), 2.0);
  EXPECT_LT(std::abs(ori::wrap_dir_deg(head("{colour_edges: true, head_busier: [lighter]}"))), 2.0);
}

// head_darker / head_brighter: a pen (white body, dark blue cap) and a lighter (red body, a plain
// metal top: no lines to count) drawn on the bin at several angles, the head at the cap and at the top.
TEST(OrientationNodes, HeadsToldByTheShadeOfTheirEnds) {
  for (const double head_deg : {0.0, 35.0, 90.0, 150.0, -120.0}) {
    cv::Mat m(320, 320, CV_8UC3, cv::Scalar(140, 89, 51));
    const cv::Point2d c(160, 160), u(std::cos(head_deg * M_PI / 180), std::sin(head_deg * M_PI / 180));
    const auto at = [&](double t) { return cv::Point(cvRound(c.x + t * u.x), cvRound(c.y + t * u.y)); };
    // The pen: 130 px, 19 px thick, its last 25 px the cap; the lighter beside it along the same axis.
    cv::line(m, at(-65), at(40), cv::Scalar(230, 240, 240), 19);
    cv::line(m, at(40), at(65), cv::Scalar(150, 25, 12), 19);
    Image img = image(m);
    img.encoding = "bgr8";
    Detection pen = detection(cv::boundingRect(std::vector<cv::Point>{at(-75), at(75)}), "marker");
    pen.box = (pen.box - cv::Point2d(10, 10)) + cv::Size2d(20, 20);
    pen.rotated = cv::RotatedRect(cv::Point2f(c), cv::Size2f(130, 19), static_cast<float>(ori::wrap_axis_deg(head_deg)));
    Detections dets;
    dets.items = {pen};
    auto head = [&](const std::string& params) {
      testing::NodeRunner n("head_tail", {GRASPFLOW_PLUGIN_DIR});
      n.params(params).push<Image>("image", img, 1).push<Detections>("detections", dets, 1);
      const auto r = n.run();
      EXPECT_TRUE(r.ok) << r.error;
      return n.outputs("detections").at(0).get<Detections>().items[0].rotated.angle;
    };
    EXPECT_LT(std::abs(ori::wrap_dir_deg(head("{head_darker: [marker]}") - head_deg)), 1.0) << head_deg;
    EXPECT_LT(std::abs(ori::wrap_dir_deg(head("{head_brighter: [marker]}") - head_deg - 180)), 1.0) << head_deg;
    // The lighter: red body, its metal top (the head) brighter.
    cv::line(m, at(-65), at(55), cv::Scalar(25, 25, 217), 25);
    cv::line(m, at(55), at(65), cv::Scalar(170, 165, 160), 23);
    dets.items[0].label = "lighter";
    EXPECT_LT(std::abs(ori::wrap_dir_deg(head("{head_brighter: [lighter]}") - head_deg)), 1.0) << head_deg;
  }
  // Ends of one shade: unknown (the axis kept, logged); a label in both lists is an error at start.
  cv::Mat m(320, 320, CV_8UC3, cv::Scalar(140, 89, 51));
  cv::line(m, {95, 160}, {225, 160}, cv::Scalar(230, 240, 240), 19);
  Image img = image(m);
  img.encoding = "bgr8";
  Detections dets;
  dets.items = {detection({85, 140, 150, 40}, "marker")};
  dets.items[0].rotated = cv::RotatedRect(cv::Point2f(160, 160), cv::Size2f(130, 19), 0.f);
  testing::NodeRunner n("head_tail", {GRASPFLOW_PLUGIN_DIR});
  n.params("{head_darker: [marker]}").push<Image>("image", img, 1).push<Detections>("detections", dets, 1);
  ASSERT_TRUE(n.run().ok);
  EXPECT_EQ(n.outputs("confidence").at(0).get<std::vector<double>>().at(0), 0.0);
  EXPECT_TRUE(logged(n, "same shade"));
  testing::NodeRunner both("head_tail", {GRASPFLOW_PLUGIN_DIR});
  both.params("{head_darker: [marker], head_brighter: [marker]}").push<Image>("image", img, 1).push<Detections>("detections", dets, 1);
  const auto r = both.run();
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("is in both"), std::string::npos) << r.error;
}

TEST(OrientationNodes, DepthGivesEq42ItsDistance) {
  const Scene s = scene();
  DepthImage depth;
  depth.depth = cv::Mat(320, 320, CV_32FC1, cv::Scalar(1.0f));
  depth.depth(cv::Rect(0, 0, 20, 20)).setTo(std::nanf(""));
  testing::NodeRunner orient("canny_hough_orientation", {GRASPFLOW_PLUGIN_DIR});
  // pixel_size given (rad per px): the camera model is not needed.
  orient.params("{object_length_m: 0.05, pixel_size: 0.000833333333}")
      .push<Image>("image", image(s.img.mat, false), 1)
      .push<Detections>("detections", s.dets, 1)
      .push<DepthImage>("depth", depth, 1);
  const auto r = orient.run();
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_NEAR(metric_sum(r, "orientation_min_length_px"), 3 * 42.0, 1e-3) << "0.7 * 0.05 / (1/1200 * 1.0 m)";
}

TEST(OrientationNodes, EmptyInputsPassThrough) {
  {
    // The box fit needs eq. 4.2's pixel scale for the part's width: an error when the node starts.
    testing::NodeRunner orient("canny_hough_orientation", {GRASPFLOW_PLUGIN_DIR});
    orient.params("{object_length_m: 0.05, min_line_length_px: 50, box_fit_deg: 10}")
        .push<Image>("image", image(bin_image()), 1)
        .push<Detections>("detections", Detections{}, 1);
    const auto r = orient.run();
    EXPECT_FALSE(r.ok);
    EXPECT_NE(r.error.find("box_fit_deg"), std::string::npos) << r.error;
  }
  const Scene s = scene();
  testing::NodeRunner orient("canny_hough_orientation", {GRASPFLOW_PLUGIN_DIR});
  orient.params("{object_length_m: 0.05}")
      .push<Image>("image", s.img, 1)
      .push<Detections>("detections", Detections{}, 1)
      .push<Image>("image", image(cv::Mat()), 2)
      .push<Detections>("detections", s.dets, 2);
  const auto r = orient.run();
  ASSERT_TRUE(r.ok) << r.error;
  const auto& out = orient.outputs("detections");
  ASSERT_EQ(out.size(), 2u);
  EXPECT_TRUE(out[0].get<Detections>().items.empty());
  EXPECT_EQ(out[1].get<Detections>().items.size(), 3u);
  for (const auto& d : out[1].get<Detections>().items) EXPECT_EQ(d.rotated.size.area(), 0.0f);
  EXPECT_TRUE(logged(orient, "empty image"));

  testing::NodeRunner head("head_tail", {GRASPFLOW_PLUGIN_DIR});
  head.push<Image>("image", s.img, 1).push<Detections>("detections", Detections{}, 1);
  ASSERT_TRUE(head.run().ok);
  EXPECT_TRUE(head.outputs("detections").at(0).get<Detections>().items.empty());
  EXPECT_TRUE(head.outputs("confidence").at(0).get<std::vector<double>>().empty());
}

TEST(OrientationNodes, BoxOverTheImageEdgeIsClipped) {
  Screw s;
  s.head_deg = 0;
  s.centre = {300, 160};
  cv::Mat m = bin_image();
  Detections dets;
  dets.items = {detection(draw_screw(m, s))};
  testing::NodeRunner orient("canny_hough_orientation", {GRASPFLOW_PLUGIN_DIR});
  orient.params("{object_length_m: 0.05, min_line_length_px: 50}")
      .push<Image>("image", image(m), 1)
      .push<Detections>("detections", dets, 1);
  ASSERT_TRUE(orient.run().ok);
  const auto& d = orient.outputs("detections").at(0).get<Detections>().items.at(0);
  EXPECT_LT(std::abs(ori::axis_diff_deg(d.rotated.angle, 0)), 1.5);
  EXPECT_LE(d.rotated.center.x, 320.0f);
}

// box_fit_deg with the class's width (class id 3 here): a bar lying over a screw's middle, whose
// edge is the strongest direction in the screw's box, is not given as the screw's axis.
TEST(OrientationNodes, BoxFitPassesOverAnotherPartsEdge) {
  Screw s;
  s.head_deg = 25;
  s.centre = {160, 160};
  cv::Mat m = bin_image();
  Detections dets;
  dets.items = {detection(draw_screw(m, s))};
  const cv::RotatedRect bar(cv::Point2f(160, 160), cv::Size2f(200, 56), 105.f);
  cv::Point2f corners[4];
  bar.points(corners);
  cv::fillConvexPoly(m, std::vector<cv::Point>(corners, corners + 4), cv::Scalar(120), cv::LINE_AA);
  add_noise(m, 3, 5);
  // 24 px lines: 0.48 of the 120 px screw at 1200 px / 0.5 m.
  const std::string base = "{object_length_m: 0.05, length_factor: 0.2, distance_m: 0.5";
  double without = 0;
  for (const bool fit : {false, true}) {
    testing::NodeRunner orient("canny_hough_orientation", {GRASPFLOW_PLUGIN_DIR});
    orient.params(base + (fit ? ", box_fit_deg: 10, object_widths_m: [0, 0, 0, 0.01]}" : "}"))
        .push<Image>("image", image(m), 1)
        .push<Detections>("detections", dets, 1);
    const auto r = orient.run();
    ASSERT_TRUE(r.ok) << r.error;
    const auto& d = orient.outputs("detections").at(0).get<Detections>().items.at(0);
    if (!fit) {
      ASSERT_GT(d.rotated.size.width, 0);
      without = d.rotated.angle;
      EXPECT_LT(std::abs(ori::axis_diff_deg(without, 105)), 3) << "the premise: the bar's edge is the strongest";
      continue;
    }
    EXPECT_GE(metric_sum(r, "orientation_unfit_directions"), 1.0);
    if (d.rotated.size.width > 0) {
      EXPECT_GT(std::abs(ori::axis_diff_deg(d.rotated.angle, 105)), 20) << d.rotated.angle;
    }
  }
}

TEST(OrientationNodes, BadParametersAreLoadErrorsAndAMissingCameraARunError) {
  for (const auto& [params, why] :
       {std::pair<std::string, std::string>{"{object_length_m: .nan}", "object_length_m"},
        {"{object_length_m: 0.05, distance_m: .nan}", "distance_m"},
        {"{object_length_m: 0.05, outlier_deg: 120}", "outlier_deg"},
        {"{object_length_m: 0.05, blur_kernel: 4}", "must be 0, 1 or odd"},
        {"{distance_m: 0.5}", "object_length_m"}}) {
    testing::NodeRunner orient("canny_hough_orientation", {GRASPFLOW_PLUGIN_DIR});
    orient.params(params).push<Image>("image", image(bin_image()), 1).push<Detections>("detections", Detections{}, 1);
    try {
      orient.run();
      ADD_FAILURE() << params << " was accepted";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
    }
  }
  const Scene s = scene();
  testing::NodeRunner orient("canny_hough_orientation", {GRASPFLOW_PLUGIN_DIR});
  orient.params("{object_length_m: 0.05}").push<Image>("image", image(s.img.mat, false), 1).push<Detections>("detections", s.dets, 1);
  const auto r = orient.run();
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("no CameraModel"), std::string::npos) << r.error;
  testing::NodeRunner head("head_tail", {GRASPFLOW_PLUGIN_DIR});
  head.params("{canny_low: 200, canny_high: 100}").push<Image>("image", s.img, 1).push<Detections>("detections", s.dets, 1);
  EXPECT_NE(head.run().error.find("canny_low <= canny_high"), std::string::npos);
}

}  // namespace
}  // namespace graspflow::test
