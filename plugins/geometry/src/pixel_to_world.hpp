// Pixel -> 3D in a robot frame, and the top grasp for what was found ([UR5-Kinect] §3.3,
// [ToF-handover] §II.D).
// Free functions, so that the node, the tests and other plugins share one implementation.
#pragma once

#include <algorithm>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "graspflow/types/camera_model.hpp"
#include "graspflow/types/detections.hpp"
#include "graspflow/types/grasp_targets.hpp"
#include "graspflow/types/object_poses.hpp"

namespace graspflow::geometry {

// Median of the valid depths (finite and > 0: NaN and 0 both mean "unknown" for a DepthImage) in
// the window x 1 window block centred on the pixel nearest to `px`, clipped to the image.
// nullopt when the window holds no valid depth. `window` must be odd and >= 1.
struct DepthSample {
  double depth = 0;  // metres
  int valid = 0;     // valid pixels used
  int total = 0;     // pixels in the (clipped) window
};
std::optional<DepthSample> window_median_depth(const cv::Mat& depth, cv::Point2d px, int window);

// The object's centre depth from per-feature votes ([ToF-handover] §II.D: "each matched feature
// proposes an object center ... adjusted by the depth information"): every feature with a relative
// depth r (its depth minus the centre's, recorded in training) and a measured depth d at its own
// pixel says the centre is at depth d - r; the median of these is robust to features whose pixel
// sees something else. nullopt when fewer than `min_features` features have both.
struct FeatureDepth {
  cv::Point2d feature;        // where the feature was seen
  double relative_depth = 0;  // NaN: unknown
};
std::optional<double> centre_depth_from_features(const cv::Mat& depth, const std::vector<FeatureDepth>& features,
                                                 int window, int min_features = 1);

// The pixel -> world of [UR5-Kinect] §2.4.1: Z [u v 1]^T = K [R|T] [X Y Z 1]^T solved for the point
// with the measured Z, then carried into the target frame: target_T_camera * K^-1 (u, v, 1) Z.
Eigen::Vector3d pixel_to_point(const CameraModel& K, cv::Point2d px, double depth,
                               const Eigen::Isometry3d& target_T_camera);

// The point where the ray through pixel `px` meets the plane z = plane_z of the target frame
// ([UR10e-binpick] §6, one shot: a 2D camera and a predefined height). The pixel is undistorted
// first when K has distortion coefficients. nullopt when the ray runs parallel to the plane or
// meets it behind the camera.
std::optional<Eigen::Vector3d> pixel_on_plane(const CameraModel& K, cv::Point2d px, double plane_z,
                                              const Eigen::Isometry3d& target_T_camera);
// The pixel with the lens distortion of K removed (K's own pixel grid); itself without coefficients.
cv::Point2d undistort_pixel(const CameraModel& K, cv::Point2d px);

// The top grasp of one oriented detection of a part lying on a surface (detections_to_grasps,
// [UR10e-binpick] §6): the picking point's ray meets the plane surface_z + the class's height
// (one shot), or, with a finite depth (the part's top along the optical axis, two shots), the ray's
// point `height` below that top. Tool z down, x along the part the way the detection's angle
// points, the fingers closing along y; width = the class's width + width_margin.
// v[class_id] where the list has it, else `fallback` (the per-class parameters' rule).
double per_class(const std::vector<double>& v, int class_id, double fallback);

struct PartGraspParams {
  double surface_z = 0;
  std::vector<double> heights, widths;  // per class id; missing: the defaults
  double default_height = 0.005, default_width = 0.02, width_margin = 0.01, max_width = 0.16;
};
struct PartGrasp {
  enum class Failure { None, NoOrientation, TooWide, NoPoint };
  std::optional<GraspTarget> target;
  Failure failure = Failure::None;
  double width = 0;  // the opening it needs, m
};
PartGrasp part_grasp(const Detection& d, std::size_t index, const CameraModel& K,
                     const Eigen::Isometry3d& target_T_camera, double depth, const PartGraspParams& p);

// A two-finger gripper's jaws at a part's grasp: the opening is at least `opening` and at least the
// part's width + `margin`; each jaw's pad is `length` along the part and `thickness` across.
struct JawParams {
  double opening = 0, margin = 0.01, length = 0.024, thickness = 0.01;  // m
  double opening_for(double width) const { return std::max(opening, width + margin); }
};
// Whether another detection of `dets` (its rotated rect, else its box) lies in what the jaws sweep
// at detection i's grasp `t` (the opening and both jaws across the axis, a pad's length along it),
// in pixels at the grasp's distance from the camera.
bool jaws_blocked(const Detections& dets, std::size_t i, const GraspTarget& t, const CameraModel& K,
                  const Eigen::Isometry3d& target_T_camera, const JawParams& jaws);
// The same with the jaws at `at` (pixels, on detection i's axis) instead of its picking point.
bool jaws_blocked(const Detections& dets, std::size_t i, const cv::Point2f& at, const GraspTarget& t,
                  const CameraModel& K, const Eigen::Isometry3d& target_T_camera, const JawParams& jaws);
// Pixels per metre at the distance of grasp `t` from the camera; 0 when it lies behind it.
double px_per_m_at(const GraspTarget& t, const CameraModel& K, const Eigen::Isometry3d& target_T_camera);

// Where else along a part's axis the jaws may close when they are blocked at its picking point: the
// shifts (px along detection `d`'s rotated.angle) to try in order: 0 first, then step_px, -step_px,
// 2 step_px, ... up to max_px each way, each keeping the pads (pad_px along the axis) on the part:
// within the chord of d's box through the picking point, and head_clearance_px clear of its head end:
// the end farther from the picking point (a screw's head, whose picking point is the thread's centre,
// [UR10e-binpick] §3.6), or with both_ends of either end (a grasp at the part's middle: its head
// may lie either way, as head_tail is often wrong in a full bin). Only {0} for a detection without
// an orientation or a box.
std::vector<double> grip_shifts_px(const Detection& d, double max_px, double step_px, double pad_px,
                                   double head_clearance_px, bool both_ends = false);

// The point on detection d's axis `from_head_px` back from its head end (the end of its box's chord
// through the picking point that its angle points to); the picking point itself when d has no
// orientation, no box, or the chord is shorter.
cv::Point2f point_from_head(const Detection& d, double from_head_px);
// Whether the corners of that sweep (target frame) all lie in one of `areas` (x_min, y_min, x_max,
// y_max each).
bool jaws_inside(const GraspTarget& t, const std::vector<double>& areas, const JawParams& jaws);
// p's x, y inside one of `areas` (x_min y_min x_max y_max each).
bool in_areas(const std::vector<double>& areas, const Eigen::Vector3d& p);

// Where detections_to_grasps closes the jaws on part i (shared with the binpick bench's plain loop):
// the places tried, in order, are `from_head` (per class) back from its head end (point_from_head)
// where set, then its picking point; around each, where the jaws are blocked (jaws.opening > 0) or
// reach out of keep_in, up to `slide` along the axis each way (grip_shifts_px; the pads
// head_clearance off the head, off both ends around the middle). The first place clear is taken,
// else the first place with its flags.
struct GripParams {
  JawParams jaws;                              // opening 0: the sweep is not checked
  std::vector<double> keep_in;                 // areas x_min, y_min, x_max, y_max; empty: anywhere
  std::vector<double> from_head, head_clearance;  // per class id, m; missing: 0
  double slide = 0, slide_step = 0.004;        // m
};
struct GripChoice {
  PartGrasp grasp;       // its target empty: grasp.failure says why
  bool blocked = false;  // another detection in the jaws' sweep
  bool inside = true;    // the sweep within keep_in
  bool slid = false;     // not at the first place tried
};
GripChoice choose_grip(const Detections& dets, std::size_t i, const CameraModel& K, const Eigen::Isometry3d& target_T_camera,
                       double depth, const PartGraspParams& grasp, const GripParams& grip);

// Log lines said once each: the same warning every frame would drown the log.
class OnceLog {
 public:
  // True the first time `msg` is seen (at most `limit` distinct messages are remembered).
  bool first(const std::string& msg, std::size_t limit = 64);

 private:
  std::vector<std::string> said_;
};

// The image direction `angle_deg` (image x towards y) as a yaw about the target frame's z axis:
// the direction is carried through the camera rotation and projected onto the target's xy plane
// (exact for a camera looking straight down, as the ur5_kinect Kinect does). Radians; 0 when the
// direction is parallel to the target z axis.
double image_angle_to_yaw(double angle_deg, const Eigen::Isometry3d& target_T_camera);

struct GraspParams {
  double width_margin = 0.01;  // m added to the object's width between the fingers
  double max_width = 0.085;    // the Robotiq 2F-85's stroke: a wider object gets no target
};

// Top grasp at `centre` (target frame, z up): the tool's z axis points down (-z, the approach),
// its y axis is the direction the fingers close along. The fingers close across the object's
// narrower horizontal side: along the object's x axis (at `yaw`) when size.x <= size.y, else along
// its y axis; the yaw is wrapped to (-90, 90] deg since a parallel gripper is symmetric under a
// half turn. nullopt when the width exceeds max_width.
std::optional<GraspTarget> top_grasp(const std::string& id, const Eigen::Vector3d& centre, double yaw,
                                     const Eigen::Vector3d& size, double score, const GraspParams& p);

}  // namespace graspflow::geometry
