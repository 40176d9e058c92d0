// graspflow orient: the orientation chain ([UR10e-binpick] §3.6 angle and picking point, §3.7
// head or tail) over a folder of images, inside boxes read from label files (a detector's, from
// graspflow yolo-detect, or the labels' own boxes to measure the orientation alone); writes each
// image's oriented boxes (NAME.obb.txt: centre = picking point, angle = tail -> head, score kept)
// for graspflow eval-orientation.
//   graspflow orient --images DIR --boxes DIR --out DIR --focal-px 1364 --distance-m 0.5 --length screw=0.05 ...
//       [--box-fit-deg 10 --width screw=0.013 ...]
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "file_list.hpp"
#include "labels.hpp"
#include "inputs.hpp"
#include "orientation.hpp"

namespace fs = std::filesystem;
namespace go = graspflow::orientation;
namespace gl = graspflow::labels;

int main(int argc, char** argv) {
  CLI::App app{"graspflow orient: angle, picking point and head of the object in each box of a folder of images "
               "([UR10e-binpick] §3.6, §3.7), written as oriented label files"};
  std::string images, boxes, out, names_file;
  double focal_px = 0, distance_m = 0.5, outlier_deg = 10, factor = 0.7, margin_px = 0, join_gap_px = 0;
  bool colour_edges = false;
  std::vector<std::string> lengths, widths, head_darker, head_brighter, head_busier;
  double box_fit_deg = 0;
  app.add_option("--images", images, "Folder of images")->required();
  app.add_option("--boxes", boxes, "Folder of label files with the boxes (NAME.txt / NAME.obb.txt; default: --images)");
  app.add_option("--out", out, "Folder for NAME.obb.txt")->required();
  app.add_option("--focal-px", focal_px, "Camera focal length, px (eq. 4.2 as f * L / Z)")->required()->check(CLI::PositiveNumber);
  app.add_option("--distance-m", distance_m, "Camera to parts, m (eq. 4.2's Distance)")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--length", lengths, "CLASS=METRES: each class's length (eq. 4.2's ObjectLength); every class met needs one")
      ->required();
  app.add_option("--names", names_file, "Class names (default: IMAGES/classes.txt)");
  app.add_option("--outlier-deg", outlier_deg, "Lines further than this from the dominant direction are dropped")->capture_default_str();
  // The rest as canny_hough_orientation's and head_tail's parameters of the same names (their README).
  app.add_option("--length-factor", factor, "Eq. 4.2's share of the expected length")->capture_default_str()->check(CLI::Range(0.05, 1.0));
  app.add_option("--box-margin-px", margin_px, "px added on each side of a box")->capture_default_str()->check(CLI::NonNegativeNumber);
  app.add_option("--join-gap-px", join_gap_px, "collinear pieces up to this far apart are one line (0: off)")->capture_default_str()->check(CLI::NonNegativeNumber);
  app.add_option("--box-fit-deg", box_fit_deg, "> 0: the lines' direction must fit the box's shape within this (0: off)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 90.0));
  app.add_option("--width", widths, "CLASS=METRES: a class's widest extent across its axis, for --box-fit-deg (default 0)");
  app.add_flag("--colour-edges", colour_edges, "edges from the colour channel with the strongest gradient, not the grey");
  app.add_option("--head-darker", head_darker, "classes whose head is the darker end");
  app.add_option("--head-brighter", head_brighter, "classes whose head is the brighter end");
  app.add_option("--head-busier", head_busier, "classes whose head is the half with more lines");
  CLI11_PARSE(app, argc, argv);
  try {
    if (boxes.empty()) boxes = images;
    const auto names = gl::read_names(names_file.empty() ? (fs::path(images) / "classes.txt").string() : names_file);
    const auto per_class = [&](const std::vector<std::string>& entries, const char* option) {
      std::map<int, double> of;
      for (const auto& l : entries) {
        const auto eq = l.find('=');
        const auto it = eq == std::string::npos ? names.end() : std::find(names.begin(), names.end(), l.substr(0, eq));
        if (it == names.end())
          throw std::runtime_error(std::string(option) + " '" + l + "': not CLASS=METRES with a class of the names file");
        of[int(it - names.begin())] = std::stod(l.substr(eq + 1));
      }
      return of;
    };
    const std::map<int, double> length_of = per_class(lengths, "--length"), width_of = per_class(widths, "--width");
    const auto files = graspflow::io::expand_pattern(images, {"png", "jpg", "jpeg", "bmp", "tif", "tiff"});
    if (files.empty()) throw std::runtime_error("no images in " + images);
    fs::create_directories(out);
    int objects = 0, found = 0, heads = 0;
    for (const auto& f : files) {
      const cv::Mat image = cv::imread(f, cv::IMREAD_COLOR);
      if (image.empty()) throw std::runtime_error(f + ": does not decode as an image");
      cv::Mat gray;
      cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
      const cv::Mat& edges_from = colour_edges ? image : gray;

      const auto in = gl::read_labels((fs::path(boxes) / fs::path(f).filename()).string(), image.size());
      std::vector<gl::Box> result;
      for (const auto& b : in.boxes) {
        ++objects;
        const auto len = length_of.find(b.cls);
        if (len == length_of.end())
          throw std::runtime_error("class '" + (b.cls < int(names.size()) ? names[std::size_t(b.cls)] : std::to_string(b.cls)) +
                                   "' has no --length");
        go::OrientationParams p;
        p.outlier_deg = outlier_deg;
        p.canny.colour = colour_edges;
        p.hough.join_gap_px = join_gap_px;
        p.hough.min_length_px = go::min_line_length_px_from_focal(len->second, focal_px, distance_m, factor);
        const cv::Rect2d box = gl::enclosing_box(b, image.size());
        p.box_fit_deg = box_fit_deg;
        p.fit_box = box;
        const auto width = width_of.find(b.cls);
        p.part_width_px = width == width_of.end() ? 0.0 : width->second * focal_px / distance_m;
        const go::Orientation o = go::estimate_orientation(edges_from, go::grown_box(box, margin_px, image.size()), p);
        if (!o.found) continue;  // no line: nothing to say about this object's angle
        ++found;
        const std::string label = b.cls >= 0 && std::size_t(b.cls) < names.size() ? names[std::size_t(b.cls)] : "";
        const cv::RotatedRect part(cv::Point2f(o.axis.picking_point), cv::Size2f(float(o.axis.along_px), float(o.axis.across_px)),
                                   float(o.axis.angle_deg));
        go::HeadTailParams hp;
        hp.canny.colour = colour_edges;
        const go::HeadTail ht = go::head_of(edges_from, gray, box, part, go::head_rule(label, head_darker, head_brighter, head_busier), hp);
        heads += ht.known;
        result.push_back({b.cls, o.axis.picking_point.x, o.axis.picking_point.y, std::max(o.axis.along_px, 1.0),
                          std::max(o.axis.across_px, 1.0), ht.known ? ht.head_deg : o.axis.angle_deg, b.score});
      }
      gl::write_obb((fs::path(out) / fs::path(f).filename()).string(), result);
    }
    std::printf("%zu images, %d boxes: %d with an angle, %d of them with head and tail told apart\n", files.size(), objects, found,
                heads);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "graspflow orient: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
