// orientation: the part's angle and its head from a 2D image, inside a detector's boxes
// ([UR10e-binpick] §3.6 "Orientation estimation", §3.7 "Second Stage Orientation", eq. 4.2).
//
// Example graph (the binpick_ur10e cell: a detector's boxes, then angle and head per box; the
// wrist camera's image carries its CameraModel, so pixel_size can stay 0):
//   camera:   {type: sim_mono_camera, params: {camera: eye_in_hand, encoding: bgr8}}
//   detector: {type: yolo_detector, params: {model: screws.cfg, weights: screws.weights}}
//   orient:   {type: canny_hough_orientation, params: {object_length_m: 0.05, distance_m: 0.5}}
//   headtail: {type: head_tail}
//   edges:
//     - camera.image -> detector.image
//     - camera.image -> orient.image
//     - detector.detections -> orient.detections
//     - camera.image -> headtail.image
//     - orient.detections -> headtail.detections
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "graspflow/plugin.hpp"
#include "graspflow/types/detections.hpp"
#include "graspflow/types/image.hpp"
#include "inputs.hpp"
#include "orientation.hpp"
#include "two_shot_node.hpp"

namespace gf = graspflow;
namespace ori = graspflow::orientation;

namespace {

using ori::gray_of;
using ori::edge_source;
using ori::search_box;

void declare_canny(gf::Contract& c) {
  c.param<double>("canny_low", 50.0, "Canny lower hysteresis threshold").range(0, 1e5);
  c.param<double>("canny_high", 150.0, "Canny upper hysteresis threshold (>= canny_low)").range(0, 1e5);
  c.param<std::int64_t>("blur_kernel", 3, "Gaussian pre-blur inside the box, px (odd); 0 or 1: none")
      .range(0, 31)
      .check<std::int64_t>([](std::int64_t k) { return k <= 1 || k % 2 == 1; }, "must be 0, 1 or odd");
  c.param<bool>("colour_edges", false,
                "colour images: edges from the channel with the strongest gradient, not from the grey (a red part "
                "on a blue bin can have the bin's grey)");
}


ori::CannyParams read_canny(const gf::Params& p) {
  ori::CannyParams c;
  c.low = p.get<double>("canny_low");
  c.high = p.get<double>("canny_high");
  c.blur_kernel = p.get<int>("blur_kernel");
  c.colour = p.get<bool>("colour_edges");
  if (c.low > c.high) throw std::invalid_argument("parameters 'canny_low'/'canny_high': needs canny_low <= canny_high");
  return c;
}

class CannyHoughOrientation : public gf::Node {
 public:
  static gf::Contract describe() {
    gf::Contract c(
        "[UR10e-binpick] §3.6: inside each detection's box, Canny edges and probabilistic Hough lines at least "
        "eq. 4.2's MinimumLength = length_factor * object_length_m / (pixel_size * distance) long; lines off the "
        "dominant direction dropped (outlier_deg, doubled-angle statistics); angle = their median; picking point "
        "= the centre of the lines (or the box centre on the axis). Direction is mod 180: head_tail resolves it");
    c.input<gf::Image>("image", "bgr8, rgb8, mono8 or mono16; its CameraModel gives the focal length when pixel_size is 0");
    c.input<gf::Detections>("detections", "boxes from a detector (YOLO in the paper)");
    c.optional_input<gf::DepthImage>("depth",
                                     "metric depth of the image's size: the median valid depth in a box is its "
                                     "Distance in eq. 4.2 (else distance_m)");
    c.primary_output<gf::Detections>(
        "detections",
        "the same items (class, label, score, box kept) with `rotated` set: centre = picking point, angle = the "
        "object's axis in (-90, 90] (image x right, y down, clockwise), width = the box's chord along the axis, "
        "height = the lines' spread across it; a box with no lines keeps rotated size 0 (unknown) and is logged");
    c.required_param<double>("object_length_m", "ObjectLength of eq. 4.2: the part's real length, m").range(1e-4, 10);
    c.param<std::vector<double>>("object_lengths_m", std::vector<double>{},
                                 "per class id: that class's ObjectLength, m; empty or missing class: object_length_m")
        .range(1e-4, 10);
    c.param<double>("length_factor", 0.7, "eq. 4.2's 0.7: the share of the expected length a line must have")
        .range(0.05, 1.0);
    c.param<double>("pixel_size", 0.0,
                    "PixelSize of eq. 4.2 as an angle, rad per pixel = pixel pitch / focal length; 0: 1 / f_px "
                    "of the image's CameraModel")
        .range(0, 1);
    c.param<double>("distance_m", 0.5, "Distance of eq. 4.2, camera to part, m (when no depth is given)")
        .range(0.01, 100);
    c.param<double>("min_line_length_px", 0.0, "when > 0: this minimum line length instead of eq. 4.2")
        .range(0, 1e5);
    c.param<double>("box_margin_px", 0.0,
                    "px added on each side of a detection's box before the search (clipped to the image): a box as "
                    "tight as the part cuts the edges along its sides out of it")
        .range(0, 1000);
    declare_canny(c);
    c.param<std::int64_t>("hough_threshold", 30, "Hough accumulator votes").range(1, 100000);
    c.param<double>("hough_rho_px", 1.0, "Hough distance resolution, px").range(0.1, 100);
    c.param<double>("hough_theta_deg", 0.5, "Hough angle resolution, degrees").range(0.01, 10);
    c.param<double>("max_line_gap_px", 2.0, "largest gap joined within one line, px (wider: false lines through the thread)").range(0, 1e4);
    c.param<bool>("refine", true, "least-squares refit of each line to its edge pixels");
    c.param<double>("join_gap_px", 0.0,
                    "> 0: collinear segments (4°, ends within 3 px) with gaps of at most this are one line before eq. 4.2's "
                    "length check (a screw's outline breaks where its thread starts); 0: each segment alone")
        .range(0, 1e4);
    c.param<double>("outlier_deg", 10.0, "lines further than this from the dominant direction are outliers")
        .range(0.1, 90);
    c.param<std::string>("picking_point", "lines",
                         "§3.6's two choices: the centre of the lines (preferred by the paper) or the box centre")
        .one_of({"lines", "box_centre"});
    c.param<double>("box_fit_deg", 0.0,
                    "> 0: the lines' direction must fit the detector's box (a part of the class's width at that angle "
                    "has that box's aspect, within this many degrees), else the next direction is tried (a part under "
                    "another has the other's edge in its box); 0: the strongest direction (§3.6)")
        .range(0, 90);
    c.param<std::vector<double>>("object_widths_m", std::vector<double>{},
                                 "per class id: the part's widest extent across its axis, m (a screw's head), for "
                                 "box_fit_deg; missing class: 0")
        .range(0, 10);
    return c;
  }

  void start(gf::NodeContext& ctx) override {
    const auto& p = ctx.params();
    params_.canny = read_canny(p);
    params_.hough.threshold = p.get<int>("hough_threshold");
    params_.hough.rho_px = p.get<double>("hough_rho_px");
    params_.hough.theta_deg = p.get<double>("hough_theta_deg");
    params_.hough.max_line_gap_px = p.get<double>("max_line_gap_px");
    params_.hough.refine = p.get<bool>("refine");
    params_.hough.join_gap_px = p.get<double>("join_gap_px");
    params_.outlier_deg = p.get<double>("outlier_deg");
    params_.picking = p.get<std::string>("picking_point") == "box_centre" ? ori::PickingPoint::BoxCentre
                                                                         : ori::PickingPoint::Lines;
    length_m_ = p.get<double>("object_length_m");
    lengths_m_ = p.get<std::vector<double>>("object_lengths_m");
    factor_ = p.get<double>("length_factor");
    pixel_size_ = p.get<double>("pixel_size");
    distance_m_ = p.get<double>("distance_m");
    fixed_min_px_ = p.get<double>("min_line_length_px");
    margin_px_ = p.get<double>("box_margin_px");
    params_.box_fit_deg = p.get<double>("box_fit_deg");
    widths_m_ = p.get<std::vector<double>>("object_widths_m");
    if (params_.box_fit_deg > 0 && fixed_min_px_ > 0)
      throw std::invalid_argument("box_fit_deg needs the pixel scale of eq. 4.2: it does not go with min_line_length_px");
  }

  void process(gf::NodeContext& ctx) override {
    const auto& img = ctx.in<gf::Image>("image");
    gf::Detections out = ctx.in<gf::Detections>("detections");
    for (auto& d : out.items) d.rotated = cv::RotatedRect();
    const cv::Mat src = edge_source(img, params_.canny);
    if (src.empty()) {
      if (!out.items.empty()) ctx.log(gf::LogLevel::Warn, "empty image: detections passed on without orientation");
      ctx.emit("detections", std::move(out));
      return;
    }
    if (out.image_size.area() == 0) out.image_size = src.size();
    const gf::DepthImage* depth = ctx.has("depth") ? &ctx.in<gf::DepthImage>("depth") : nullptr;
    if (depth && (depth->depth.size() != src.size() || depth->depth.type() != CV_32FC1)) {
      ctx.log(gf::LogLevel::Warn, "input 'depth': not a CV_32F image of the image's size; distance_m used");
      depth = nullptr;
    }
    for (std::size_t i = 0; i < out.items.size(); ++i) {
      auto& d = out.items[i];
      const cv::Rect2d box = search_box(d, margin_px_, src.size());
      ori::OrientationParams p = params_;
      const auto of_class = [&](const std::vector<double>& v, double otherwise) {
        return d.class_id >= 0 && static_cast<std::size_t>(d.class_id) < v.size() ? v[static_cast<std::size_t>(d.class_id)]
                                                                                 : otherwise;
      };
      if (fixed_min_px_ > 0) {
        p.hough.min_length_px = fixed_min_px_;
      } else {
        const double scale = px_per_m(img, depth, box);
        p.hough.min_length_px = factor_ * of_class(lengths_m_, length_m_) * scale;
        p.part_width_px = of_class(widths_m_, 0.0) * scale;
        p.fit_box = d.box;
      }
      const ori::Orientation o = ori::estimate_orientation(src, box, p);
      if (o.unfit > 0) ctx.record("orientation_unfit_directions", o.unfit);
      ctx.record("orientation_found", o.found ? 1.0 : 0.0);
      ctx.record("orientation_min_length_px", p.hough.min_length_px);
      if (!o.found) {
        ctx.log(gf::LogLevel::Warn, "detection " + std::to_string(i) + " ('" + d.label + "'): no lines of at least " +
                                        std::to_string(cvRound(p.hough.min_length_px)) +
                                        " px in its box; kept without orientation");
        continue;
      }
      ctx.record("orientation_lines", o.inliers);
      d.rotated = cv::RotatedRect(cv::Point2f(o.axis.picking_point),
                                  cv::Size2f(static_cast<float>(o.axis.along_px), static_cast<float>(o.axis.across_px)),
                                  static_cast<float>(o.axis.angle_deg));
    }
    ctx.emit("detections", std::move(out));
  }

 private:
  // Eq. 4.2's scale for one box, px per metre of the part: 1 / (PixelSize * Distance), the distance
  // from the depth image where it has one, the pixel size from the parameter or the camera model.
  double px_per_m(const gf::Image& img, const gf::DepthImage* depth, const cv::Rect2d& box) const {
    double distance = distance_m_;
    if (depth) {
      const cv::Rect roi = cv::Rect(box) & cv::Rect(0, 0, depth->depth.cols, depth->depth.rows);
      std::vector<float> z;
      for (int y = roi.y; y < roi.y + roi.height; ++y)
        for (int x = roi.x; x < roi.x + roi.width; ++x) {
          const float v = depth->depth.at<float>(y, x);
          if (std::isfinite(v) && v > 0) z.push_back(v);
        }
      if (!z.empty()) {
        std::nth_element(z.begin(), z.begin() + static_cast<std::ptrdiff_t>(z.size() / 2), z.end());
        distance = z[z.size() / 2];
      }
    }
    if (pixel_size_ > 0) return ori::min_line_length_px(1.0, pixel_size_, distance, 1.0);
    const gf::CameraModel* cam = img.camera ? &*img.camera : depth && depth->camera ? &*depth->camera : nullptr;
    if (!cam || !(cam->fx > 0 && cam->fy > 0))
      throw std::invalid_argument("pixel_size is 0 and the image has no CameraModel: set pixel_size "
                                  "(pitch / focal length) or min_line_length_px");
    // A line can point any way: the mean of the two focal lengths.
    return ori::min_line_length_px_from_focal(1.0, 0.5 * (cam->fx + cam->fy), distance, 1.0);
  }

  ori::OrientationParams params_;
  std::vector<double> lengths_m_, widths_m_;
  double length_m_ = 0, factor_ = 0.7, pixel_size_ = 0, distance_m_ = 0.5, fixed_min_px_ = 0, margin_px_ = 0;
};

class HeadTailNode : public gf::Node {
 public:
  static gf::Contract describe() {
    gf::Contract c(
        "[UR10e-binpick] §3.7: each oriented detection's box split in two halves across its axis; the half with "
        "more short lines (or edge pixels) is the tail (the thread), the other the head. The angle is turned to "
        "point tail -> head, (-180, 180]");
    c.input<gf::Image>("image", "bgr8, rgb8, mono8 or mono16 (the intermediate station's shot in the paper)");
    c.input<gf::Detections>("detections", "oriented detections (canny_hough_orientation); rotated size 0: skipped");
    c.primary_output<gf::Detections>(
        "detections",
        "the same items; rotated.angle = head direction, tail -> head, in (-180, 180] where known, the axis "
        "angle unchanged where unknown; score kept");
    c.output<std::vector<double>>("confidence",
                                  "one per item, in order: 1 - head count / tail count; 0 when unknown "
                                  "(no lines, equal halves, no orientation)");
    declare_canny(c);
    c.param<std::string>("count", "lines", "what the halves are compared by").one_of({"lines", "edge_pixels"});
    c.param<std::int64_t>("hough_threshold", 5, "Hough votes of the short lines").range(1, 100000);
    c.param<double>("min_line_length_px", 6.0, "shortest line counted, px (a thread flank)").range(1, 1e5);
    c.param<double>("max_line_gap_px", 2.0, "largest gap joined within one line, px").range(0, 1e4);
    c.param<std::vector<std::string>>("head_busier", std::vector<std::string>{},
                                      "labels whose head is the half with MORE lines (a lighter's metal top, a "
                                      "pen's cap have more edges than their plain body); the paper's rule, for "
                                      "screws, is the other way");
    c.param<std::vector<std::string>>("head_darker", std::vector<std::string>{},
                                      "labels whose head is told by shade, not lines: the darker end of the part "
                                      "(a pen's dark cap); before head_busier");
    c.param<std::vector<std::string>>("head_brighter", std::vector<std::string>{},
                                      "labels whose head is the brighter end of the part (a lighter's metal top on "
                                      "a red body); before head_busier");
    c.param<double>("shade_end_fraction", 0.15, "the share of the part's length at each end whose shade is compared")
        .range(0.01, 0.5);
    c.param<double>("shade_min_difference", 8.0, "grey levels the ends must differ by, else the head is unknown")
        .range(0, 255);
    return c;
  }

  void start(gf::NodeContext& ctx) override {
    const auto& p = ctx.params();
    head_busier_ = p.get<std::vector<std::string>>("head_busier");
    head_darker_ = p.get<std::vector<std::string>>("head_darker");
    head_brighter_ = p.get<std::vector<std::string>>("head_brighter");
    shade_end_ = p.get<double>("shade_end_fraction");
    shade_min_ = p.get<double>("shade_min_difference");
    for (const auto& l : head_darker_)
      if (std::find(head_brighter_.begin(), head_brighter_.end(), l) != head_brighter_.end())
        throw std::invalid_argument("parameters 'head_darker'/'head_brighter': label '" + l + "' is in both");
    params_.canny = read_canny(p);
    params_.mode = p.get<std::string>("count") == "edge_pixels" ? ori::CountMode::EdgePixels : ori::CountMode::Lines;
    params_.hough.threshold = p.get<int>("hough_threshold");
    params_.hough.min_length_px = p.get<double>("min_line_length_px");
    params_.hough.max_line_gap_px = p.get<double>("max_line_gap_px");
  }

  void process(gf::NodeContext& ctx) override {
    const auto& img = ctx.in<gf::Image>("image");
    gf::Detections out = ctx.in<gf::Detections>("detections");
    std::vector<double> confidence(out.items.size(), 0.0);
    const cv::Mat src = edge_source(img, params_.canny);
    const cv::Mat grey = head_darker_.empty() && head_brighter_.empty() ? cv::Mat() : gray_of(img);
    if (src.empty() && !out.items.empty())
      ctx.log(gf::LogLevel::Warn, "empty image: detections passed on, head unknown");
    for (std::size_t i = 0; i < out.items.size() && !src.empty(); ++i) {
      auto& d = out.items[i];
      if (!(d.rotated.size.width > 0 && d.rotated.size.height > 0)) {
        ctx.record("head_tail_known", 0.0);
        continue;  // no orientation to resolve: canny_hough_orientation already said why
      }
      const ori::HeadRule rule = ori::head_rule(d.label, head_darker_, head_brighter_, head_busier_);
      const bool by_shade = rule == ori::HeadRule::Darker || rule == ori::HeadRule::Brighter;
      const ori::HeadTail h = ori::head_of(src, grey, search_box(d), d.rotated, rule, params_, shade_end_, shade_min_);
      ctx.record("head_tail_known", h.known ? 1.0 : 0.0);
      if (!h.known) {
        ctx.log(gf::LogLevel::Warn, "detection " + std::to_string(i) + " ('" + d.label + "'): head unknown (" +
                                        (by_shade ? "its ends have the same shade" : "no lines, or as many in both halves") + ")");
        continue;
      }
      ctx.record("head_tail_confidence", h.confidence);
      d.rotated.angle = static_cast<float>(h.head_deg);
      confidence[i] = h.confidence;
    }
    ctx.emit("detections", std::move(out));
    ctx.emit("confidence", std::move(confidence));
  }

 private:
  ori::HeadTailParams params_;
  std::vector<std::string> head_busier_, head_darker_, head_brighter_;
  double shade_end_ = 0.15, shade_min_ = 8;
};

}  // namespace

GRASPFLOW_PLUGIN("orientation", "0.1.0", GRASPFLOW_NODE(CannyHoughOrientation, "canny_hough_orientation"),
                 GRASPFLOW_NODE(HeadTailNode, "head_tail"), GRASPFLOW_NODE(ori::TwoShotDepthNode, "two_shot_depth"))
