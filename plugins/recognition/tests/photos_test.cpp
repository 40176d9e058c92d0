// The recogniser on real photographs (Debian's opencv-doc samples, GRASPFLOW_OPENCV_SAMPLES), as
// a user runs it: `graspflow train-views` makes a one-view model, and tests/graphs/find_in_photos.yaml
// (image_files -> sift_features -> view_cluster_recognizer -> json_writer) finds it in another
// photograph. Ground truth: the box's corners in box_in_scene.png labelled by hand
// (tests/data/box_in_scene_labels.yaml); for the graffiti wall, the dataset's own homography
// graf1 -> graf3 (H1to3p.xml, from the Oxford affine-covariant-features set).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "shell_run.hpp"

namespace fs = std::filesystem;
using graspflow::test_support::shell;

namespace {

const fs::path kSamples = GRASPFLOW_OPENCV_SAMPLES;
const fs::path kHere = fs::path(GRASPFLOW_SOURCE_DIR) / "plugins/recognition/tests";

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

// The recordings and outputs of a test process go with it.
const fs::path& work_dir() { return graspflow::test_support::process_work_dir("gf_recognition_photos"); }

bool have_samples() { return fs::exists(kSamples / "box.png"); }

struct Found {
  bool ok = false;
  cv::Point2d centre;
  cv::Rect2d box;
  double angle_deg = 0, scale = 0, confidence = 0;
  int inliers = 0;
  std::string log;
};

fs::path model_file(const std::string& tag) { return work_dir() / (tag + ".yml.gz"); }

// train-views on `image` (inside `mask` when given): the model `tag`; false and the log on failure.
bool train(const std::string& tag, const fs::path& image, const fs::path& mask, std::string& log) {
  const auto r = shell(std::string(GRASPFLOW_CLI) + " train-views -q " + q(image) +
                       (mask.empty() ? "" : " --mask " + q(mask)) + " --name " + tag + " -o " + q(model_file(tag)));
  log += r.output;
  return r.status == 0;
}

// The graph with model `tag` on `scene`: the object, if it was found.
Found find(const std::string& tag, const fs::path& scene) {
  Found f;
  const fs::path out = work_dir() / (tag + "_" + scene.stem().string() + ".jsonl");
  const auto run = shell(std::string(GRASPFLOW_CLI) + " run " + q(kHere / "graphs/find_in_photos.yaml") +
                         " -q --set images=" + q(scene) + " --set model=" + q(model_file(tag)) + " --set out=" + q(out));
  f.log = run.output;
  if (run.status != 0) return f;
  std::ifstream in(out);
  std::string line;
  if (!std::getline(in, line)) return f;
  const auto j = nlohmann::json::parse(line);
  if (!j.contains("objects")) return f;  // nothing emitted: not found
  for (const auto& o : j["objects"]["objects"]) {
    if (o["id"] != tag) continue;
    f.ok = true;
    f.centre = {o["pixel"][0], o["pixel"][1]};
    f.box = {o["box"][0], o["box"][1], o["box"][2], o["box"][3]};
    f.angle_deg = o["angle_deg"];
    f.scale = o["scale"];
    f.inliers = o["inliers"];
    f.confidence = o["confidence"];
  }
  return f;
}

Found train_and_find(const std::string& tag, const fs::path& image, const fs::path& mask, const fs::path& scene) {
  std::string log;
  if (!train(tag, image, mask, log)) return Found{false, {}, {}, 0, 0, 0, 0, log};
  Found f = find(tag, scene);
  f.log = log + f.log;
  return f;
}

// Where two segments' lines cross: the box's diagonals meet at the image of its centre, which
// a homography keeps.
cv::Point2d crossing(cv::Point2d a0, cv::Point2d a1, cv::Point2d b0, cv::Point2d b1) {
  const cv::Point2d r = a1 - a0, s = b1 - b0;
  const double t = (b0 - a0).cross(s) / r.cross(s);
  return a0 + t * r;
}

TEST(RecognitionPhotos, FindsTheBoxInTheClutteredScene) {
  if (!have_samples()) GTEST_SKIP() << "no " << kSamples << " (Debian package opencv-doc)";
  cv::FileStorage labels((kHere / "data/box_in_scene_labels.yaml").string(), cv::FileStorage::READ);
  ASSERT_TRUE(labels.isOpened());
  std::vector<cv::Point2d> c;
  for (const auto& n : labels["corners"]) c.emplace_back(double(n[0]), double(n[1]));
  ASSERT_EQ(c.size(), 4u);
  const cv::Point2d centre = crossing(c[0], c[2], c[1], c[3]);

  const Found f = train_and_find("box", kSamples / "box.png", {}, kSamples / "box_in_scene.png");
  ASSERT_TRUE(f.ok) << f.log;
  const double err = cv::norm(f.centre - centre);
  std::printf("box_in_scene: centre found (%.1f, %.1f), labelled (%.1f, %.1f): error %.1f px; %d inliers\n", f.centre.x,
              f.centre.y, centre.x, centre.y, err, f.inliers);
  // The labels are good to a few pixels, and the recogniser fits a similarity to a box seen in
  // perspective (its far edge 17% shorter than its near one), whose centre it carries over.
  EXPECT_LT(err, 10.0);

  // The box: the found outline's bounding box against the labelled corners'.
  std::vector<cv::Point2f> cf(c.begin(), c.end());
  const cv::Rect2d truth = cv::boundingRect(cf);
  const double iou = (truth & f.box).area() / (truth | f.box).area();
  std::printf("box_in_scene: box found [%.0f %.0f %.0f %.0f], labelled [%.0f %.0f %.0f %.0f]: IoU %.2f\n", f.box.x, f.box.y,
              f.box.width, f.box.height, truth.x, truth.y, truth.width, truth.height, iou);
  EXPECT_GT(iou, 0.7);
  // In-plane turn: the labelled top edge's direction (image y down, as cv::KeyPoint angles).
  const cv::Point2d top = c[1] - c[0];
  const double labelled_deg = std::atan2(top.y, top.x) * 180 / M_PI;
  EXPECT_NEAR(std::remainder(f.angle_deg - labelled_deg, 360.0), 0.0, 5.0) << "found " << f.angle_deg;
  // Scale: the labelled box's mean side over box.png's (324 x 223).
  const double labelled_scale = 0.25 * (cv::norm(c[1] - c[0]) / 324 + cv::norm(c[2] - c[3]) / 324 +
                                        cv::norm(c[3] - c[0]) / 223 + cv::norm(c[2] - c[1]) / 223);
  EXPECT_NEAR(f.scale / labelled_scale, 1.0, 0.15) << "found " << f.scale << ", labelled " << labelled_scale;

  // Photographs without the box. At the recogniser's default min_inliers (10) a one-view model
  // of 604 features can gather a chance cluster (building.jpg: 12 inliers of 169 ratio-test
  // matches), so what is asserted is the margin a threshold needs: any such find has under a
  // quarter of the true find's inliers and confidence.
  std::printf("box.png model on photographs without the box:\n| photograph | found | inliers | confidence |\n|---|---|---|---|\n");
  std::printf("| box_in_scene.png (the box) | yes | %d | %.2f |\n", f.inliers, f.confidence);
  for (const char* other : {"graf1.png", "building.jpg", "fruits.jpg", "home.jpg", "baboon.jpg"}) {
    const Found none = find("box", kSamples / other);
    std::printf("| %s | %s | %d | %.2f |\n", other, none.ok ? "yes (false)" : "no", none.inliers, none.confidence);
    EXPECT_EQ(none.log.find("error"), std::string::npos) << none.log;
    if (!none.ok) continue;
    EXPECT_LT(4 * none.inliers, f.inliers) << other;
    EXPECT_LT(4 * none.confidence, f.confidence) << other;
  }
}

// How far a similarity can follow the homography over a region: fit one to H in least squares on
// a grid over the region, and take the largest change of the residual from the centre's. Each
// feature's centre vote is its location minus its similarity-mapped offset, i.e. H(c) plus that
// change at the feature, so the median vote lies within it of the true centre H(c).
double similarity_limit(const cv::Mat& H, const cv::Rect& r) {
  std::vector<cv::Point2d> p, hp;
  for (int y = 0; y <= 10; ++y)
    for (int x = 0; x <= 10; ++x) p.emplace_back(r.x + 0.1 * x * (r.width - 1), r.y + 0.1 * y * (r.height - 1));
  const cv::Point2d c(r.x + 0.5 * (r.width - 1), r.y + 0.5 * (r.height - 1));
  p.push_back(c);
  cv::perspectiveTransform(p, hp, H);
  cv::Mat A(int(2 * p.size()), 4, CV_64F), b(int(2 * p.size()), 1, CV_64F), s;
  for (int i = 0; i < int(p.size()); ++i) {
    const double rows[2][4] = {{p[i].x, -p[i].y, 1, 0}, {p[i].y, p[i].x, 0, 1}};
    for (int k = 0; k < 2; ++k) {
      for (int j = 0; j < 4; ++j) A.at<double>(2 * i + k, j) = rows[k][j];
      b.at<double>(2 * i + k) = k == 0 ? hp[i].x : hp[i].y;
    }
  }
  cv::solve(A, b, s, cv::DECOMP_SVD);
  const auto residual = [&](std::size_t i) {
    const double a = s.at<double>(0), bb = s.at<double>(1);
    return hp[i] - cv::Point2d(a * p[i].x - bb * p[i].y + s.at<double>(2), bb * p[i].x + a * p[i].y + s.at<double>(3));
  };
  const cv::Point2d rc = residual(p.size() - 1);
  double worst = 0;
  for (std::size_t i = 0; i + 1 < p.size(); ++i) worst = std::max(worst, cv::norm(residual(i) - rc));
  return worst;
}

TEST(RecognitionPhotos, FindsGraffitiRegionsUnderTheDatasetsHomography) {
  if (!have_samples()) GTEST_SKIP() << "no " << kSamples << " (Debian package opencv-doc)";
  cv::FileStorage hs((kSamples / "H1to3p.xml").string(), cv::FileStorage::READ);
  cv::Mat H;
  hs["H13"] >> H;
  ASSERT_EQ(H.size(), cv::Size(3, 3));
  const cv::Mat graf1 = cv::imread((kSamples / "graf1.png").string());
  ASSERT_FALSE(graf1.empty());

  // Regions of the wall, each trained as its own one-view model from graf1 (the mask's centroid
  // is the model's centre) and looked for in graf3, ~40 degrees further round.
  const std::vector<cv::Rect> regions{{150, 100, 200, 200}, {450, 100, 200, 200}, {150, 340, 200, 200},
                                      {450, 340, 200, 200}, {250, 170, 300, 300}};
  std::printf("\ngraf1 -> graf3 (H1to3p.xml): one-view model of a graf1 region, found in graf3\n");
  std::printf("| region (x, y, w, h) | true centre in graf3 | found | error px | similarity's limit px | inliers |\n"
              "|---|---|---|---|---|---|\n");
  for (std::size_t i = 0; i < regions.size(); ++i) {
    const cv::Rect& r = regions[i];
    cv::Mat mask = cv::Mat::zeros(graf1.size(), CV_8U);
    mask(r).setTo(255);
    const fs::path mask_file = work_dir() / ("region" + std::to_string(i) + "_mask.png");
    ASSERT_TRUE(cv::imwrite(mask_file.string(), mask));
    // The mask's centroid in pixel coordinates (pixel centres at integers).
    const cv::Point2d c1(r.x + 0.5 * (r.width - 1), r.y + 0.5 * (r.height - 1));
    std::vector<cv::Point2d> mapped;
    cv::perspectiveTransform(std::vector<cv::Point2d>{c1}, mapped, H);
    const Found f = train_and_find("region" + std::to_string(i), kSamples / "graf1.png", mask_file, kSamples / "graf3.png");
    ASSERT_TRUE(f.ok) << "region " << i << " not found:\n" << f.log;
    const double err = cv::norm(f.centre - mapped[0]), limit = similarity_limit(H, r);
    std::printf("| %d, %d, %d, %d | (%.1f, %.1f) | (%.1f, %.1f) | %.1f | %.1f | %d |\n", r.x, r.y, r.width, r.height,
                mapped[0].x, mapped[0].y, f.centre.x, f.centre.y, err, limit, f.inliers);
    // graf3 sees the wall obliquely, which a similarity cannot follow across a region (its limit
    // is 25-40 px here); the affine refinement (Lowe 2004 §7.4) does: within 2% of the image
    // diagonal, the handover issue's bar for 40-60 degrees out of plane.
    EXPECT_LT(err, 0.02 * std::hypot(double(graf1.cols), double(graf1.rows))) << "region " << i;
  }
}

}  // namespace
