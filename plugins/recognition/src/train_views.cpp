// graspflow-train-views (run as `graspflow train-views ...`): builds a view-clustered SIFT model
// from training images of one object ([ToF-handover] §II.B) and writes it to a versioned model
// file.
//
//   graspflow train-views img/*.png -o cube.yml.gz --object-size 0.1,0.1,0.1 --mask masks/*.png
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "clustering.hpp"

namespace rec = graspflow::recognition;

namespace {

void progress(std::size_t done, std::size_t total, std::size_t views, const std::string& name) {
  const int width = 30;
  const int filled = static_cast<int>(width * done / std::max<std::size_t>(1, total));
  std::string bar(static_cast<std::size_t>(filled), '=');
  if (filled < width) bar += '>' + std::string(static_cast<std::size_t>(width - filled - 1), ' ');
  std::fprintf(stderr, "\r[%s] %zu/%zu  %zu view%s  %-30.30s", bar.c_str(), done, total, views, views == 1 ? "" : "s",
               name.c_str());
  std::fflush(stderr);
}

cv::Mat read(const std::string& path, int flags, const std::string& what) {
  cv::Mat m = cv::imread(path, flags);
  if (m.empty()) throw std::runtime_error("cannot read " + what + " '" + path + "'");
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Train a view-clustered SIFT object model (Lowe's view clustering) from images of one object.\n"
               "Each image is matched to the model views so far: e <= T merges it into the view it matches,\n"
               "e > T starts a new view linked to it, no match starts a new cluster (T = 0.05 x image size)."};
  app.name("graspflow train-views");
  std::vector<std::string> images, masks, depths, centres;
  std::string output, name = "object";
  std::vector<double> size{0, 0, 0};
  int background = -1;
  bool quiet = false;
  graspflow::features::SiftParams sift;
  rec::ClusterParams cp;
  app.add_option("images", images, "Training images, in the order the object was turned")->required()->check(CLI::ExistingFile);
  app.add_option("-o,--output", output, "Model file to write (.yml, .yml.gz, .xml, .json)")->required();
  app.add_option("--name", name, "Object name reported by the recognizer")->capture_default_str();
  app.add_option("--object-size", size, "Object size W,H,D in metres")->delimiter(',')->expected(3);
  app.add_option("--mask", masks, "One mask per image (non-zero on the object)")->check(CLI::ExistingFile);
  app.add_option("--depth", depths, "One depth image per image: 16-bit millimetres or 32-bit float metres")
      ->check(CLI::ExistingFile);
  app.add_option("--centre", centres,
                 "One text file per image holding 'u v z': the pixel of the object's 3D centre and its depth (m) "
                 "along the optical axis; the features point to it and, with --depth, their depths are relative to "
                 "it (default: the mask's centroid and the visible surface's median depth)")
      ->check(CLI::ExistingFile);
  app.add_option("--background", background,
                 "Without --mask: pixels whose channels are all >= this are background (white background: 240)")
      ->check(CLI::Range(0, 255));
  app.add_option("--octave-layers", sift.octave_layers, "SIFT layers per octave")->capture_default_str();
  app.add_option("--contrast-threshold", sift.contrast_threshold, "SIFT contrast threshold")->capture_default_str();
  app.add_option("--edge-threshold", sift.edge_threshold, "SIFT edge threshold")->capture_default_str();
  app.add_option("--sigma", sift.sigma, "SIFT sigma")->capture_default_str();
  app.add_option("--nfeatures", sift.nfeatures, "SIFT features kept per image (0: all)")->capture_default_str();
  app.add_option("--ratio", cp.match.ratio, "Lowe's ratio test")->capture_default_str()->check(CLI::Range(0.1, 1.0));
  app.add_option("--threshold-fraction", cp.threshold_fraction, "T as a fraction of the maximum image dimension")
      ->capture_default_str()->check(CLI::Range(0.001, 1.0));
  app.add_flag("-q,--quiet", quiet, "No progress bar and no per-image lines");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;  // usage errors exit 2, as the graspflow CLI's do
  }
  // Failures are reported below in one line each; OpenCV's own log would repeat them.
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);

  try {
    if (!masks.empty() && masks.size() != images.size())
      throw std::runtime_error("--mask: " + std::to_string(masks.size()) + " masks for " + std::to_string(images.size()) +
                               " images (give one per image)");
    if (!depths.empty() && depths.size() != images.size())
      throw std::runtime_error("--depth: " + std::to_string(depths.size()) + " depth images for " +
                               std::to_string(images.size()) + " images (give one per image)");
    if (!centres.empty() && centres.size() != images.size())
      throw std::runtime_error("--centre: " + std::to_string(centres.size()) + " centre files for " +
                               std::to_string(images.size()) + " images (give one per image)");
    for (double s : size)
      if (!std::isfinite(s) || s < 0) throw std::runtime_error("--object-size: sizes must be finite and >= 0");
    rec::ViewClusterer vc(sift, cp, name, Eigen::Vector3d(size[0], size[1], size[2]));
    const bool bar = !quiet && isatty(STDERR_FILENO);
    std::vector<std::string> lines;
    for (std::size_t i = 0; i < images.size(); ++i) {
      if (bar) progress(i, images.size(), vc.model().views.size(), images[i]);
      const cv::Mat bgr = read(images[i], cv::IMREAD_COLOR, "image");
      rec::TrainingImage t;
      t.name = images[i];
      cv::cvtColor(bgr, t.grey, cv::COLOR_BGR2GRAY);
      if (!masks.empty()) {
        t.mask = read(masks[i], cv::IMREAD_GRAYSCALE, "mask");
        if (t.mask.size() != t.grey.size()) throw std::runtime_error("mask '" + masks[i] + "' is not the image's size");
        t.mask = t.mask > 0;
      } else if (background >= 0) {
        cv::inRange(bgr, cv::Scalar::all(background), cv::Scalar::all(255), t.mask);
        cv::bitwise_not(t.mask, t.mask);
      }
      if (!depths.empty()) {
        const cv::Mat d = read(depths[i], cv::IMREAD_ANYDEPTH, "depth image");
        if (d.size() != t.grey.size()) throw std::runtime_error("depth '" + depths[i] + "' is not the image's size");
        if (d.type() == CV_16UC1) d.convertTo(t.depth, CV_32F, 0.001);
        else if (d.type() == CV_32FC1) t.depth = d;
        else throw std::runtime_error("depth '" + depths[i] + "' must be 16-bit (mm) or 32-bit float (m)");
      }
      if (!centres.empty()) {
        std::ifstream in(centres[i]);
        double u = 0, v = 0, z = 0;
        if (!(in >> u >> v >> z) || !std::isfinite(u) || !std::isfinite(v) || !(z > 0))
          throw std::runtime_error("centre file '" + centres[i] + "' must hold 'u v z' (pixels, metres > 0)");
        t.centre = cv::Point2f(float(u), float(v));
        t.centre_depth = float(z);
      }
      const rec::TrainingStep s = vc.add(t);
      char line[512], e[32] = "     -";
      if (s.matched_view >= 0) std::snprintf(e, sizeof e, "%6.2f", s.error);
      std::snprintf(line, sizeof line, "%3zu %-40s %-15s view %d  e %s  T %.1f  %d features, %d inliers, %d added",
                    i + 1, images[i].c_str(), rec::to_string(s.kind), s.view, e, s.threshold, s.features, s.inliers,
                    s.added);
      lines.push_back(line);
    }
    if (bar) {
      progress(images.size(), images.size(), vc.model().views.size(), "done");
      std::fputc('\n', stderr);
    }
    if (!quiet)
      for (const auto& l : lines) std::cout << l << "\n";
    rec::save_model(vc.model(), output);
    std::cout << "wrote " << output << ": '" << name << "', " << vc.model().views.size() << " views, "
              << vc.model().feature_count() << " features from " << images.size() << " images\n";
  } catch (const std::exception& e) {
    std::cerr << "graspflow train-views: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
