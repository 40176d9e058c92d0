#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <opencv2/imgproc.hpp>

#include "clustering.hpp"
#include "cube_scene.hpp"
#include "model.hpp"

namespace graspflow::recognition {
namespace {

std::string temp_path(const std::string& name) { return ::testing::TempDir() + "/" + name; }

ViewModel small_model() {
  const testdata::TexturedCube cube(9);
  ViewClusterer vc({}, {}, "cube_9", Eigen::Vector3d(0.1, 0.12, 0.08));
  for (double yaw : {0.0, 10.0, 40.0}) {
    TrainingImage t;
    cv::cvtColor(cube.render({yaw, 0, 1, {}}, {}, &t.mask), t.grey, cv::COLOR_BGR2GRAY);
    t.name = std::to_string(static_cast<int>(yaw));
    vc.add(t);
  }
  return vc.model();
}

void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

std::string load_error(const std::string& path) {
  try {
    load_model(path);
  } catch (const ModelError& e) {
    return e.what();
  }
  return "";
}

TEST(ModelFile, RoundTripsEverything) {
  const ViewModel m = small_model();
  ASSERT_GE(m.views.size(), 1u);
  for (const std::string ext : {".yml", ".yml.gz"}) {
    const std::string path = temp_path("model" + ext);
    save_model(m, path);
    const ViewModel r = load_model(path);
    EXPECT_EQ(r.name, "cube_9");
    EXPECT_EQ(r.object_size, m.object_size);
    EXPECT_EQ(r.training_max_dimension, m.training_max_dimension);
    EXPECT_EQ(r.threshold_fraction, m.threshold_fraction);
    ASSERT_EQ(r.views.size(), m.views.size());
    for (std::size_t v = 0; v < m.views.size(); ++v) {
      const ModelView &a = m.views[v], &b = r.views[v];
      EXPECT_EQ(a.links, b.links);
      EXPECT_EQ(a.images, b.images);
      EXPECT_EQ(a.centre, b.centre);
      EXPECT_EQ(a.extent, b.extent);
      EXPECT_EQ(a.outline, b.outline);
      ASSERT_EQ(a.features.size(), b.features.size());
      EXPECT_EQ(cv::norm(a.descriptors, b.descriptors, cv::NORM_INF), 0.0);
      for (std::size_t i = 0; i < a.features.size(); ++i) {
        EXPECT_EQ(a.features[i].pt, b.features[i].pt);
        EXPECT_EQ(a.features[i].offset, b.features[i].offset);
        EXPECT_EQ(a.features[i].root, b.features[i].root);
        EXPECT_EQ(a.features[i].source, b.features[i].source);
        EXPECT_TRUE(std::isnan(b.features[i].depth));
      }
    }
  }
}

TEST(ModelFile, WrongVersionCorruptOrMissingIsAClearError) {
  const std::string good = temp_path("good.yml");
  save_model(small_model(), good);
  std::ifstream in(good);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());

  const std::string v2 = temp_path("v2.yml");
  std::string t2 = text;
  t2.replace(t2.find("version: 1"), 10, "version: 2");
  write(v2, t2);
  EXPECT_NE(load_error(v2).find("has version 2, this build reads version 1"), std::string::npos) << load_error(v2);

  const std::string cut = temp_path("cut.yml");
  write(cut, text.substr(0, text.size() / 2));
  EXPECT_NE(load_error(cut).find("model file '" + cut + "'"), std::string::npos) << load_error(cut);

  const std::string garbage = temp_path("garbage.yml");
  write(garbage, std::string("\x01\x02 not yaml {{{ [[[", 20));
  EXPECT_FALSE(load_error(garbage).empty());

  const std::string other = temp_path("other.yml");
  write(other, "%YAML:1.0\n---\nformat: camera-calibration\nversion: 1\n");
  EXPECT_NE(load_error(other).find("not a view model"), std::string::npos) << load_error(other);

  EXPECT_NE(load_error(temp_path("missing.yml")).find("does not exist"), std::string::npos);
}

}  // namespace
}  // namespace graspflow::recognition
