// graspflow-stereo-figures (run as `graspflow stereo-figures`): the pictures of [Stereo-RT100]
// Fig. 3–5 from one frame of the stereo_rt100 graph as it runs — the left view, the disparity,
// the ground removed, the opening, the grown regions, the SIFT names and the box models — each a
// PNG, and all of them side by side in fig3.png. The pictures are the graph's own outputs
// (observed, not recomputed), so they show what the cell sees.
//
//   graspflow stereo-figures --out docs/setups/images/stereo_rt100 [--frame 3] [--set KEY=VALUE ...]
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "graspflow/types/detections.hpp"
#include "graspflow/types/ground_truth.hpp"
#include "graspflow/types/image.hpp"
#include "graspflow/types/object_poses.hpp"
#include "tool_run.hpp"

namespace fs = std::filesystem;
namespace gf = graspflow;

namespace {

// Disparity in false colour (near = red), unknown black, on a fixed range so that stages compare.
cv::Mat colour(const cv::Mat& d, double lo, double hi) {
  cv::Mat scaled(d.size(), CV_8U, cv::Scalar(0)), known(d.size(), CV_8U, cv::Scalar(0));
  for (int y = 0; y < d.rows; ++y)
    for (int x = 0; x < d.cols; ++x) {
      const float v = d.at<float>(y, x);
      if (!(v > 0)) continue;
      scaled.at<std::uint8_t>(y, x) = cv::saturate_cast<std::uint8_t>(255.0 * (v - lo) / (hi - lo));
      known.at<std::uint8_t>(y, x) = 255;
    }
  cv::Mat out, black(d.size(), CV_8UC3, cv::Scalar(0, 0, 0));
  cv::applyColorMap(scaled, out, cv::COLORMAP_JET);
  out.copyTo(black, known);
  return black;
}

cv::Mat grey_bgr(const gf::Image& img) {
  cv::Mat out;
  if (img.mat.channels() == 1) cv::cvtColor(img.mat, out, cv::COLOR_GRAY2BGR);
  else out = img.mat.clone();
  return out;
}

void label(cv::Mat& img, const std::string& text) {
  cv::putText(img, text, {6, 16}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
  cv::putText(img, text, {6, 16}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
}

template <class T>
const T& at_frame(const gf::stereo::tools::Observed& o, const std::string& port, std::size_t frame) {
  const auto it = o.packets.find(port);
  if (it == o.packets.end() || it->second.size() <= frame)
    throw std::runtime_error("the graph produced no frame " + std::to_string(frame) + " on '" + port + "'");
  return it->second[frame].get<T>();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Pictures of the stereo_rt100 chain ([Stereo-RT100] Fig. 3-5) from one frame of its graph"};
  std::string graph = "graphs/stereo_rt100.yaml", out = "stereo_figures";
  std::vector<std::string> sets, plugin_paths;
  std::size_t frame = 3;
  app.add_option("--graph", graph, "the cell's graph (its perception nodes: match, average, ground, open, regions, find, box)")
      ->capture_default_str();
  app.add_option("--frame", frame, "frame shown (0-based; the mean over M frames needs M - 1 before it)")->capture_default_str();
  app.add_option("--out", out, "output folder")->capture_default_str();
  app.add_option("--set", sets, "KEY=VALUE overrides, as for graspflow run");
  app.add_option("--plugin-path", plugin_paths, "plugin folders searched first");
  CLI11_PARSE(app, argc, argv);
  try {
    gf::PluginRegistry registry;
    gf::stereo::tools::load_plugins(registry, plugin_paths);
    // No grasp targets: the pictures are of perception, and a pick would bring the arm into view.
    sets.insert(sets.begin(), "box.labels=[no_grasp]");
    const std::vector<std::string> ports = {"triclops.left", "match.disparity", "average.disparity", "ground.disparity",
                                            "open.disparity", "regions.regions", "find.regions", "box.objects",
                                            "triclops.ground_truth"};
    const auto o = gf::stereo::tools::run_observed(registry, graph, sets, std::int64_t(frame) + 1, ports);
    const auto& left = at_frame<gf::Image>(o, "triclops.left", frame);
    const auto& disp = at_frame<gf::Disparity>(o, "average.disparity", frame);
    double lo = 1e9, hi = 0;
    for (int y = 0; y < disp.disparity.rows; ++y)
      for (int x = 0; x < disp.disparity.cols; ++x) {
        const float v = disp.disparity.at<float>(y, x);
        if (v > 0) lo = std::min(lo, double(v)), hi = std::max(hi, double(v));
      }
    if (!(hi > lo)) throw std::runtime_error("the disparity of frame " + std::to_string(frame) + " is empty");
    std::vector<std::pair<std::string, cv::Mat>> panels;
    panels.emplace_back("a_left", grey_bgr(left));
    panels.emplace_back("b_disparity", colour(at_frame<gf::Disparity>(o, "match.disparity", frame).disparity, lo, hi));
    panels.emplace_back("c_averaged", colour(disp.disparity, lo, hi));
    panels.emplace_back("d_ground_removed", colour(at_frame<gf::Disparity>(o, "ground.disparity", frame).disparity, lo, hi));
    panels.emplace_back("e_opened", colour(at_frame<gf::Disparity>(o, "open.disparity", frame).disparity, lo, hi));
    {
      const auto& regions = at_frame<gf::Detections>(o, "regions.regions", frame);
      cv::Mat img(disp.disparity.size(), CV_8UC3, cv::Scalar(0, 0, 0));
      cv::RNG rng(5);
      for (const auto& r : regions.items) img.setTo(cv::Scalar(rng.uniform(60, 255), rng.uniform(60, 255), rng.uniform(60, 255)), r.mask);
      panels.emplace_back("f_regions", img);
    }
    {
      cv::Mat img = grey_bgr(left);
      for (const auto& r : at_frame<gf::Detections>(o, "find.regions", frame).items) {
        cv::rectangle(img, r.box, cv::Scalar(0, 255, 0), 1);
        cv::putText(img, r.label + " " + std::to_string(int(r.score)), r.box.tl() + cv::Point2d(0, -3), cv::FONT_HERSHEY_SIMPLEX,
                    0.4, cv::Scalar(0, 255, 0), 1, cv::LINE_AA);
      }
      panels.emplace_back("g_sift", img);
    }
    {
      // The box models projected into the left view through the graph's frames.
      cv::Mat img = grey_bgr(left);
      const auto& objects = at_frame<gf::ObjectPoses>(o, "box.objects", frame);
      const auto T = o.frames.find(left.frame_id, objects.frame_id);
      if (T && left.camera) {
        for (const auto& b : objects.objects) {
          std::vector<cv::Point> px;
          for (int k = 0; k < 8; ++k) {
            const Eigen::Vector3d corner((k & 1 ? 0.5 : -0.5) * b.size.x(), (k & 2 ? 0.5 : -0.5) * b.size.y(),
                                         (k & 4 ? 0.5 : -0.5) * b.size.z());
            const auto p = left.camera->project(*T * (b.pose * corner));
            px.emplace_back(p ? cv::Point(int(std::lround(p->x())), int(std::lround(p->y()))) : cv::Point(-1, -1));
          }
          for (int a = 0; a < 8; ++a)
            for (int c = a + 1; c < 8; ++c)
              if (__builtin_popcount(unsigned(a ^ c)) == 1) cv::line(img, px[std::size_t(a)], px[std::size_t(c)], cv::Scalar(0, 200, 255), 1, cv::LINE_AA);
          const auto centre = left.camera->project(*T * b.pose.translation());
          if (centre) cv::drawMarker(img, cv::Point(int(centre->x()), int(centre->y())), cv::Scalar(0, 0, 255), cv::MARKER_CROSS, 8, 1);
        }
      }
      panels.emplace_back("h_box", img);
    }
    fs::create_directories(out);
    std::vector<cv::Mat> row1, row2;
    for (std::size_t k = 0; k < panels.size(); ++k) {
      cv::imwrite((fs::path(out) / (panels[k].first + ".png")).string(), panels[k].second);
      cv::Mat shown = panels[k].second.clone();
      label(shown, panels[k].first.substr(2));
      (k < 4 ? row1 : row2).push_back(shown);
    }
    cv::Mat top, bottom, all;
    cv::hconcat(row1, top);
    cv::hconcat(row2, bottom);
    cv::vconcat(top, bottom, all);
    cv::imwrite((fs::path(out) / "fig3.png").string(), all);
    std::printf("wrote %zu pictures and fig3.png of frame %zu to %s\n", panels.size(), frame, out.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "graspflow stereo-figures: %s\n", e.what());
    return 1;
  }
  return 0;
}
