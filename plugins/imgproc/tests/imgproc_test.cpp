#include <gtest/gtest.h>

#include "graspflow/testing.hpp"
#include "graspflow/types/contours.hpp"
#include "graspflow/types/image.hpp"
#include "graspflow/types/object_poses.hpp"
#include "kernels.hpp"

namespace graspflow::test {
namespace {

Image frame(int i) {
  Image img;
  img.mat = imgproc::synthetic_frame(i, 320, 240, 3);
  img.frame_id = "cam";
  return img;
}

TEST(SyntheticFrames, SameIndexSameFrame) {
  const cv::Mat a = imgproc::synthetic_frame(7, 64, 48, 2), b = imgproc::synthetic_frame(7, 64, 48, 2);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a, imgproc::synthetic_frame(8, 64, 48, 2), cv::NORM_INF), 0.0);
}

// The full chain blur -> Canny -> contours -> moments finds each drawn shape's centre.
TEST(ImgprocNodes, PipelineFindsTheDrawnShapes) {
  testing::NodeRunner blur("gaussian_blur", {GRASPFLOW_PLUGIN_DIR});
  testing::NodeRunner canny("canny_edges", {GRASPFLOW_PLUGIN_DIR});
  testing::NodeRunner contours("find_contours", {GRASPFLOW_PLUGIN_DIR});
  testing::NodeRunner moments("contour_moments", {GRASPFLOW_PLUGIN_DIR});
  blur.push<Image>("image", frame(12), 1);
  ASSERT_TRUE(blur.run().ok);
  canny.push("image", blur.outputs("image").at(0));
  ASSERT_TRUE(canny.run().ok);
  contours.push("image", canny.outputs("edges").at(0));
  ASSERT_TRUE(contours.run().ok);
  moments.push("contours", contours.outputs("contours").at(0));
  ASSERT_TRUE(moments.run().ok);
  const auto& blobs = moments.outputs("blobs").at(0).get<ObjectPoses>().objects;
  const auto truth = imgproc::synthetic_centres(12, 320, 240, 3);
  ASSERT_EQ(blobs.size(), truth.size());
  for (const auto& c : truth) {
    double best = 1e9;
    for (const auto& b : blobs) best = std::min(best, cv::norm(b.pixel - c));
    EXPECT_LT(best, 1.0) << "no blob within 1 px of the shape at " << c;
  }
}

TEST(ImgprocNodes, EmptyImageIsAClearError) {
  testing::NodeRunner blur("gaussian_blur", {GRASPFLOW_PLUGIN_DIR});
  blur.push<Image>("image", Image{}, 5);
  const auto r = blur.run();
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("node 'node' (type 'gaussian_blur') failed at timestamp 5: input 'image' is empty"),
            std::string::npos)
      << r.error;
}

TEST(ImgprocNodes, EvenKernelIsRejectedAtStart) {
  testing::NodeRunner blur("gaussian_blur", {GRASPFLOW_PLUGIN_DIR});
  blur.params("{kernel: 4}").push<Image>("image", frame(0), 1);
  const auto r = blur.run();
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("failed to start: parameter 'kernel' must be odd, got 4"), std::string::npos) << r.error;
}

}  // namespace
}  // namespace graspflow::test
