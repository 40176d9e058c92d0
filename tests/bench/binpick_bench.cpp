// The binpick_ur10e perception ([UR10e-binpick] §3.4-§3.7, §6: YOLO, Canny + Hough orientation and
// picking point, head / tail, top grasps on the bin floor): time per decision on the wrist camera's
// 640x480 images, two ways on the same images in the same run:
//   (1) the plain loop: the four steps as a C++ loop calling the plugins' libraries directly
//       (plugins/yolo/src/yolo.hpp's Detector, plugins/orientation/src/orientation.hpp,
//       plugins/geometry/src/pixel_to_world.hpp), with the parameters read from the graph below
//       and each step doing what its node does (its own grey conversion included);
//   (2) tests/bench/binpick.yaml, graphs/binpick_ur10e/perception.yaml's nodes fed by a replay
//       source, through run_graph at 1 and 2 threads, and one shot at a time (max_in_flight 1, as
//       the cell runs it: the arm waits for each decision) with OpenCV's own 2 threads.
// The images are rendered once, before any clock, by graphs/binpick_ur10e/cell.yaml's wrist camera
// through the embedding API: N bins (seeds 0..N-1, pose_jitter 0.03, yaw_jitter 180), frame 2 of
// each, the arm at its start pose; a probe keeps the Image and base_link <- camera_optical at that
// shot (binpick.yaml holds it as a static frame). Times run from the first image to the last targets
// (network loaded before: start(), the loop's set-up), medians over repetitions in random order;
// per decision: mean = time / decisions, p50 = median interval between decisions. Nothing asserted.
//   binpick_bench [--quick] [--frames N (default 40)] [--bins N (default 8)] [--opencv-threads N (default 1)]
//                 [google benchmark flags]
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <mutex>
#include <opencv2/core/utility.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "bench_run.hpp"
#include "bench_stats.hpp"
#include "graspflow/runtime.hpp"
#include "graspflow/types/detections.hpp"
#include "graspflow/types/grasp_targets.hpp"
#include "graspflow/types/image.hpp"
#include "inputs.hpp"
#include "orientation.hpp"
#include "pixel_to_world.hpp"
#include "yolo.hpp"

namespace gf = graspflow;
namespace ori = graspflow::orientation;
using graspflow::bench::cpu_seconds;
using graspflow::bench::cv_percent;
using graspflow::bench::median;

namespace {

using Clock = std::chrono::steady_clock;
constexpr int kShotFrame = 2;  // the wrist camera's frame kept per bin (parts settled)
constexpr gf::Timestamp kPeriod = 200'000'000;  // the cell's 5 fps

bool g_quick = false;
int g_opencv_threads = 1, g_bins = 8;
std::int64_t g_frames = 40;
std::int64_t frames() { return g_quick ? std::min<std::int64_t>(g_frames, 4) : g_frames; }

std::vector<gf::Image> g_recorded;
std::vector<Eigen::Isometry3d> g_shot_pose;  // base_link <- camera_optical at each recorded shot

// ---------------------------------------------------------------- replay source and probe
class ImageReplay : public gf::Node {
 public:
  static gf::Contract describe() {
    gf::Contract c("binpick_bench: the recorded wrist-camera images in turn, as fast as they are taken, 200 ms apart in time");
    c.output<gf::Image>("image", "bgr8 with its CameraModel, frame_id camera_optical");
    return c;
  }
  void process(gf::NodeContext& ctx) override {
    const auto i = ctx.invocation();
    ctx.set_timestamp((i + 1) * kPeriod);
    ctx.emit("image", g_recorded[static_cast<std::size_t>(i) % g_recorded.size()]);
  }
};

// In the rendering run: the latest image and the camera's pose in base_link at its time.
std::optional<gf::Image> g_probe_image;
std::optional<Eigen::Isometry3d> g_probe_pose;
class ShotProbe : public gf::Node {
 public:
  static gf::Contract describe() {
    gf::Contract c("binpick_bench: keeps the latest image and base_link <- its optical frame at its timestamp");
    c.input<gf::Image>("image", "camera.image");
    return c;
  }
  void process(gf::NodeContext& ctx) override {
    g_probe_image = ctx.in<gf::Image>("image");
    g_probe_pose = ctx.frames().find("base_link", g_probe_image->frame_id, ctx.timestamp());
  }
};

gf::PluginRegistry& registry() {
  static const std::unique_ptr<gf::PluginRegistry> reg = [] {
    auto r = graspflow::bench::plugin_registry({GRASPFLOW_PLUGIN_DIR});
    r->add_builtin(gf::NodeType{"binpick_image_replay", &ImageReplay::describe, &gf::create_node<ImageReplay>}, "binpick_bench");
    r->add_builtin(gf::NodeType{"binpick_shot_probe", &ShotProbe::describe, &gf::create_node<ShotProbe>}, "binpick_bench");
    return r;
  }();
  return *reg;
}

const gf::GraphModel& bench_graph() {
  static const auto g =
      graspflow::bench::checked(gf::load_graph_file(std::string(GRASPFLOW_SOURCE_DIR) + "/tests/bench/binpick.yaml", registry()), "tests/bench/binpick.yaml");
  return *g;
}

// The cell's wrist camera over `bins` bins, once: frame kShotFrame of each kept in memory.
void record_shots(int bins) {
  const std::string text =
      "graph: binpick_bench_render\n"
      "description: the binpick_ur10e cell's wrist camera, rendered once for binpick_bench\n"
      "include: [../../graphs/binpick_ur10e/cell.yaml]\n"
      "nodes:\n  probe: {type: binpick_shot_probe}\n"
      "edges:\n  - camera.image -> probe.image\n";
  for (int seed = 0; seed < bins; ++seed) {
    gf::LoadOptions lo;
    lo.overrides = {"seed=" + std::to_string(seed), "pose_jitter=0.03", "yaw_jitter=180", "wrist.masks=false",
                    "wrist.visibility=false"};
    const auto cell = graspflow::bench::checked(gf::load_graph_text(text, "binpick_bench (render)", registry(), lo,
                                                  std::string(GRASPFLOW_SOURCE_DIR) + "/tests/bench"),
                              "graphs/binpick_ur10e/cell.yaml");
    g_probe_image.reset(), g_probe_pose.reset();
    gf::RunOptions ro;
    ro.frames = kShotFrame + 1;
    ro.threads = 1;
    ro.on_log = [](const std::string&, gf::LogLevel, const std::string&) {};
    const auto r = gf::run_graph(*cell, ro);
    if (!r.ok) throw std::runtime_error("rendering bin " + std::to_string(seed) + ": " + r.error);
    if (!g_probe_image || !g_probe_pose || !g_probe_image->camera)
      throw std::runtime_error("rendering bin " + std::to_string(seed) + ": no image, camera pose or CameraModel");
    g_recorded.push_back(*g_probe_image);
    g_shot_pose.push_back(*g_probe_pose);
  }
}

// binpick.yaml's static camera frame against the shots' poses: the line to put there if they differ.
void check_camera_frame() {
  const Eigen::Isometry3d T = bench_graph().frames.lookup("base_link", "camera_optical");
  for (std::size_t k = 0; k < g_shot_pose.size(); ++k) {
    const Eigen::Isometry3d& S = g_shot_pose[k];
    const double dt = (S.translation() - T.translation()).norm();
    const double da = Eigen::AngleAxisd(S.rotation().transpose() * T.rotation()).angle();
    if (dt < 1e-4 && da < 1e-4) continue;
    const Eigen::Quaterniond q(S.rotation());
    std::fprintf(stderr,
                 "binpick_bench: tests/bench/binpick.yaml's camera frame is %.1f mm / %.3f deg off the shot of bin %zu; "
                 "the line for it:\n  - {parent: base_link, child: camera_optical, translation: [%.9f, %.9f, %.9f], "
                 "quaternion: [%.9f, %.9f, %.9f, %.9f]}\n",
                 1e3 * dt, da * 180 / M_PI, k, S.translation().x(), S.translation().y(), S.translation().z(), q.x(), q.y(), q.z(),
                 q.w());
    return;
  }
}

const gf::NodeModel& node_of(const gf::GraphModel& g, const std::string& name) {
  for (const auto& n : g.nodes)
    if (n.name == name) return n;
  throw std::runtime_error("tests/bench/binpick.yaml has no node '" + name + "'");
}

ori::CannyParams read_canny(const gf::Params& p) {
  ori::CannyParams c;
  c.low = p.get<double>("canny_low");
  c.high = p.get<double>("canny_high");
  c.blur_kernel = p.get<int>("blur_kernel");
  c.colour = p.get<bool>("colour_edges");
  return c;
}

// ---------------------------------------------------------------- (1) the plain loop
// What each frame gave, to check that the loop and the graph did the same work.
struct Outcome {
  int detections = 0, oriented = 0, heads = 0, targets = 0;
  void add(const Outcome& o) { detections += o.detections, oriented += o.oriented, heads += o.heads, targets += o.targets; }
};
constexpr int kStages = 4;
const char* const kStageNodes[kStages] = {"detector", "orient", "headtail", "to_grasps"};

class PlainChain {
 public:
  explicit PlainChain(const gf::GraphModel& g) : frames_(g.frames) {
    const gf::Params& d = node_of(g, "detector").params;
    gf::yolo::DetectorOptions o;
    o.model = d.get<std::string>("model");
    o.weights = d.get<std::string>("weights");
    o.names = d.get<std::string>("names");
    o.input = {d.get<int>("input_width"), d.get<int>("input_height")};
    o.letterbox = d.get<bool>("letterbox");
    o.confidence = d.get<double>("confidence");
    o.nms_iou = d.get<double>("nms_iou");
    o.flips = d.get<std::string>("flips");
    o.box_vote = d.get<bool>("box_vote");
    o.head = gf::yolo::head_from_string(d.get<std::string>("head"));
    o.backend = d.get<std::string>("backend");
    o.target = d.get<std::string>("target");
    detector_ = std::make_unique<gf::yolo::Detector>(o);
    const gf::Params& p = node_of(g, "orient").params;
    orient_.canny = read_canny(p);
    orient_.hough.threshold = p.get<int>("hough_threshold");
    orient_.hough.rho_px = p.get<double>("hough_rho_px");
    orient_.hough.theta_deg = p.get<double>("hough_theta_deg");
    orient_.hough.max_line_gap_px = p.get<double>("max_line_gap_px");
    orient_.hough.refine = p.get<bool>("refine");
    orient_.hough.join_gap_px = p.get<double>("join_gap_px");
    orient_.outlier_deg = p.get<double>("outlier_deg");
    orient_.picking = p.get<std::string>("picking_point") == "box_centre" ? ori::PickingPoint::BoxCentre : ori::PickingPoint::Lines;
    length_m_ = p.get<double>("object_length_m"), factor_ = p.get<double>("length_factor");
    lengths_m_ = p.get<std::vector<double>>("object_lengths_m"), margin_px_ = p.get<double>("box_margin_px");
    pixel_size_ = p.get<double>("pixel_size"), distance_m_ = p.get<double>("distance_m");
    fixed_min_px_ = p.get<double>("min_line_length_px");
    orient_.box_fit_deg = p.get<double>("box_fit_deg");
    widths_m_ = p.get<std::vector<double>>("object_widths_m");
    const gf::Params& h = node_of(g, "headtail").params;
    head_.canny = read_canny(h);
    head_.mode = h.get<std::string>("count") == "edge_pixels" ? ori::CountMode::EdgePixels : ori::CountMode::Lines;
    head_.hough.threshold = h.get<int>("hough_threshold");
    head_.hough.min_length_px = h.get<double>("min_line_length_px");
    head_.hough.max_line_gap_px = h.get<double>("max_line_gap_px");
    head_busier_ = h.get<std::vector<std::string>>("head_busier");
    head_darker_ = h.get<std::vector<std::string>>("head_darker");
    head_brighter_ = h.get<std::vector<std::string>>("head_brighter");
    shade_end_ = h.get<double>("shade_end_fraction"), shade_min_ = h.get<double>("shade_min_difference");
    const gf::Params& t = node_of(g, "to_grasps").params;
    target_frame_ = t.get<std::string>("target_frame"), camera_frame_ = t.get<std::string>("camera_frame");
    grasp_.surface_z = t.get<double>("surface_z");
    grasp_.heights = t.get<std::vector<double>>("heights"), grasp_.widths = t.get<std::vector<double>>("widths");
    grasp_.default_height = t.get<double>("default_height"), grasp_.default_width = t.get<double>("default_width");
    grasp_.width_margin = t.get<double>("width_margin"), grasp_.max_width = t.get<double>("max_width");
    min_score_ = t.get<double>("min_score");
    grip_.jaws.opening = t.get<double>("jaw_opening_m"), grip_.jaws.margin = t.get<double>("jaw_margin_m");
    grip_.jaws.length = t.get<double>("jaw_length_m"), grip_.jaws.thickness = t.get<double>("jaw_thickness_m");
    skip_blocked_ = t.get<std::string>("blocked") == "skip", grip_.keep_in = t.get<std::vector<double>>("keep_in");
    grip_.from_head = t.get<std::vector<double>>("grip_from_head_m");
    grip_.head_clearance = t.get<std::vector<double>>("head_clearance_m");
    grip_.slide = t.get<double>("grip_slide_m"), grip_.slide_step = t.get<double>("grip_slide_step_m");
  }


  // One decision; stage_s[k] += the seconds of step k.
  Outcome process(const gf::Image& img, gf::Timestamp ts, double* stage_s) {
    Outcome out;
    auto t0 = Clock::now();
    auto lap = [&](int k) {
      const auto now = Clock::now();
      stage_s[k] += std::chrono::duration<double>(now - t0).count();
      t0 = now;
    };
    // yolo_detector
    gf::Detections dets = detector_->detect(img.mat);
    dets.frame_id = img.frame_id;
    out.detections = int(dets.items.size());
    lap(0);
    // canny_hough_orientation
    const gf::CameraModel& cam = *img.camera;
    {
      const cv::Mat src = ori::edge_source(img, orient_.canny);
      if (dets.image_size.area() == 0) dets.image_size = src.size();
      for (auto& d : dets.items) {
        d.rotated = cv::RotatedRect();
        ori::OrientationParams p = orient_;
        const auto of_class = [&](const std::vector<double>& v, double otherwise) {
          return d.class_id >= 0 && std::size_t(d.class_id) < v.size() ? v[std::size_t(d.class_id)] : otherwise;
        };
        // Eq. 4.2's scale, px per metre of the part (the node's px_per_m without a depth input).
        const double scale = pixel_size_ > 0 ? ori::min_line_length_px(1.0, pixel_size_, distance_m_, 1.0)
                                             : ori::min_line_length_px_from_focal(1.0, 0.5 * (cam.fx + cam.fy), distance_m_, 1.0);
        p.hough.min_length_px = fixed_min_px_ > 0 ? fixed_min_px_ : factor_ * of_class(lengths_m_, length_m_) * scale;
        if (fixed_min_px_ <= 0) {
          p.part_width_px = of_class(widths_m_, 0.0) * scale;
          p.fit_box = d.box;
        }
        const ori::Orientation o = ori::estimate_orientation(src, ori::search_box(d, margin_px_, src.size()), p);
        if (!o.found) continue;
        ++out.oriented;
        d.rotated = cv::RotatedRect(cv::Point2f(o.axis.picking_point),
                                    cv::Size2f(float(o.axis.along_px), float(o.axis.across_px)), float(o.axis.angle_deg));
      }
    }
    lap(1);
    // head_tail
    {
      const cv::Mat src = ori::edge_source(img, head_.canny);
      const cv::Mat grey = head_darker_.empty() && head_brighter_.empty() ? cv::Mat() : ori::gray_of(img);
      for (auto& d : dets.items) {
        if (!(d.rotated.size.width > 0 && d.rotated.size.height > 0)) continue;
        const ori::HeadRule rule = ori::head_rule(d.label, head_darker_, head_brighter_, head_busier_);
        const ori::HeadTail h = ori::head_of(src, grey, ori::search_box(d), d.rotated, rule, head_, shade_end_, shade_min_);
        if (!h.known) continue;
        ++out.heads;
        d.rotated.angle = float(h.head_deg);
      }
    }
    lap(2);
    // detections_to_grasps (one shot: the predefined height, no measured depth)
    const auto T = frames_.find(target_frame_, camera_frame_.empty() ? img.frame_id : camera_frame_, ts);
    gf::GraspTargets targets, blocked_last;
    targets.frame_id = target_frame_;
    for (std::size_t i = 0; T && i < dets.items.size(); ++i) {
      if (dets.items[i].score < min_score_) continue;
      auto c = gf::geometry::choose_grip(dets, i, cam, *T, std::numeric_limits<double>::quiet_NaN(), grasp_, grip_);
      if (!c.grasp.target) continue;
      // The jaws' sweep: skipped (blocked: skip) or last; over a keep_in area's edge: skipped.
      if (c.blocked && skip_blocked_) continue;
      if (!c.inside) continue;
      (c.blocked ? blocked_last : targets).targets.push_back(std::move(*c.grasp.target));
    }
    auto by_score = [](const gf::GraspTarget& a, const gf::GraspTarget& b) { return a.score > b.score; };
    std::stable_sort(targets.targets.begin(), targets.targets.end(), by_score);
    std::stable_sort(blocked_last.targets.begin(), blocked_last.targets.end(), by_score);
    for (auto& t : blocked_last.targets) targets.targets.push_back(std::move(t));
    out.targets = int(targets.targets.size());
    lap(3);
    return out;
  }

 private:
  gf::FrameTree frames_;
  std::unique_ptr<gf::yolo::Detector> detector_;
  ori::OrientationParams orient_;
  double length_m_ = 0, factor_ = 0.7, pixel_size_ = 0, distance_m_ = 0.5, fixed_min_px_ = 0, margin_px_ = 0;
  std::vector<double> lengths_m_, widths_m_;
  ori::HeadTailParams head_;
  std::vector<std::string> head_busier_, head_darker_, head_brighter_;
  double shade_end_ = 0.15, shade_min_ = 8;
  gf::geometry::GripParams grip_;
  bool skip_blocked_ = false;
  std::string target_frame_, camera_frame_;
  gf::geometry::PartGraspParams grasp_;
  double min_score_ = 0;
};

// ---------------------------------------------------------------- samples and the table
struct Samples {
  std::vector<double> seconds, cores, p50_ms, latency_p50_ms;  // per repetition
  Outcome totals;                                               // of the last repetition
  double stage_ms[kStages] = {0, 0, 0, 0};                      // mean per decision, last repetition
};
std::map<std::string, Samples> g_samples;
std::string g_current;

// decided[i]: when decision i was out; `start` when the first image was. The median interval.
double median_interval_ms(Clock::time_point start, const std::vector<Clock::time_point>& decided) {
  std::vector<double> d;
  for (const auto& t : decided) d.push_back(1e3 * std::chrono::duration<double>(t - start).count()), start = t;
  return median(d);
}

Samples& record(benchmark::State& state, double seconds, double cpu, double p50_ms, const Outcome& totals) {
  state.SetIterationTime(seconds);
  auto& s = g_samples[g_current];
  s.seconds.push_back(seconds);
  s.cores.push_back(cpu / seconds);
  s.p50_ms.push_back(p50_ms);
  s.totals = totals;
  state.counters["fps"] = double(frames()) / seconds;
  state.counters["ms_per_decision"] = 1e3 * seconds / double(frames());
  return s;
}

const gf::Image& shot(std::int64_t i) { return g_recorded[std::size_t(i) % g_recorded.size()]; }

void plain_loop(benchmark::State& state, int opencv_threads) {
  const std::int64_t n = frames();
  for (auto _ : state) {
    cv::setNumThreads(opencv_threads);
    PlainChain chain(bench_graph());  // set-up: the network loaded and run once, as the node's start()
    Outcome totals;
    double stage_s[kStages] = {0, 0, 0, 0};
    std::vector<Clock::time_point> decided;
    const double c0 = cpu_seconds();
    const auto t0 = Clock::now();
    for (std::int64_t i = 0; i < n; ++i) {
      totals.add(chain.process(shot(i), (i + 1) * kPeriod, stage_s));
      decided.push_back(Clock::now());
    }
    const double wall = std::chrono::duration<double>(decided.back() - t0).count();
    auto& s = record(state, wall, cpu_seconds() - c0, median_interval_ms(t0, decided), totals);
    for (int k = 0; k < kStages; ++k) s.stage_ms[k] = 1e3 * stage_s[k] / double(n);
  }
  state.SetItemsProcessed(state.iterations() * n);
}

// What the machine gives two threads now: two plain loops at once, each over all the frames.
// 2 x t(loop) / t(this) is 2.0 with two free cores; the graph at 2 threads cannot gain more.
void BM_Binpick_ParallelCapacity(benchmark::State& state) {
  const std::int64_t n = frames();
  for (auto _ : state) {
    cv::setNumThreads(1);
    PlainChain a(bench_graph()), b(bench_graph());
    Outcome totals[2];
    const double c0 = cpu_seconds();
    const auto t0 = Clock::now();
    std::vector<std::thread> loops;
    for (int k = 0; k < 2; ++k)
      loops.emplace_back([&, k] {
        double stage_s[kStages] = {0, 0, 0, 0};
        for (std::int64_t i = 0; i < n; ++i) totals[k].add((k ? b : a).process(shot(i), (i + 1) * kPeriod, stage_s));
      });
    for (auto& t : loops) t.join();
    const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
    record(state, wall, cpu_seconds() - c0, 0, totals[0]);
  }
  state.SetItemsProcessed(state.iterations() * 2 * n);
}

void graph(benchmark::State& state, int threads, int max_in_flight, int opencv_threads) {
  const std::int64_t n = frames();
  for (auto _ : state) {
    gf::RunOptions opt;
    opt.threads = threads;
    opt.frames = n;
    opt.max_in_flight = max_in_flight;
    opt.opencv_threads = opencv_threads;
    opt.on_log = [](const std::string&, gf::LogLevel, const std::string&) {};
    // From the first image leaving the source (every node started) to the last frame's targets.
    std::vector<Clock::time_point> out(static_cast<std::size_t>(n)), decided;
    std::vector<double> latency_ms;
    double c_first = 0, c_last = 0;
    Outcome totals;
    auto index = [](const gf::Packet& p) { return std::size_t(p.timestamp() / kPeriod - 1); };
    opt.observe["camera.image"] = [&](const gf::Packet& p) {
      if (index(p) == 0) c_first = cpu_seconds();
      if (index(p) < out.size()) out[index(p)] = Clock::now();
    };
    opt.observe["detector.detections"] = [&](const gf::Packet& p) { totals.detections += int(p.get<gf::Detections>().items.size()); };
    opt.observe["orient.detections"] = [&](const gf::Packet& p) {
      for (const auto& d : p.get<gf::Detections>().items) totals.oriented += d.rotated.size.area() > 0;
    };
    opt.observe["headtail.confidence"] = [&](const gf::Packet& p) {
      for (double c : p.get<std::vector<double>>()) totals.heads += c > 0;
    };
    opt.observe["to_grasps.targets"] = [&](const gf::Packet& p) {
      totals.targets += int(p.get<gf::GraspTargets>().targets.size());
      decided.push_back(Clock::now());
      if (index(p) < out.size()) latency_ms.push_back(1e3 * std::chrono::duration<double>(decided.back() - out[index(p)]).count());
      c_last = cpu_seconds();
    };
    const auto r = gf::run_graph(bench_graph(), opt);
    if (!r.ok) return state.SkipWithError(r.error.c_str());
    if (decided.size() != std::size_t(n)) return state.SkipWithError("not every frame reached to_grasps.targets");
    auto& s = record(state, std::chrono::duration<double>(decided.back() - out[0]).count(), c_last - c_first,
                     median_interval_ms(out[0], decided), totals);
    s.latency_p50_ms.push_back(median(latency_ms));
    for (int k = 0; k < kStages; ++k) {
      const auto it = r.report.nodes.find(kStageNodes[k]);
      s.stage_ms[k] = it == r.report.nodes.end() ? 0 : it->second.latency.mean_ms;
    }
  }
  state.SetItemsProcessed(state.iterations() * n);
}

void BM_Binpick_PlainLoop(benchmark::State& s) { plain_loop(s, g_opencv_threads); }
void BM_Binpick_PlainLoop_OpenCV2(benchmark::State& s) { plain_loop(s, 2); }
void BM_Binpick_Graph1(benchmark::State& s) { graph(s, 1, 0, g_opencv_threads); }
void BM_Binpick_Graph2(benchmark::State& s) { graph(s, 2, 0, g_opencv_threads); }
void BM_Binpick_Graph2_OneShot_OpenCV2(benchmark::State& s) { graph(s, 2, 1, 2); }

void print_table() {
  auto has = [](const std::string& name) { return g_samples.count(name) && !g_samples[name].seconds.empty(); };
  auto t = [&](const std::string& name) { return has(name) ? median(g_samples[name].seconds) : 0.0; };
  const double n = double(frames());
  const auto& img = g_recorded.front();
  std::printf("\nbinpick_ur10e perception, %dx%d, %lld decisions over %zu bins; OpenCV threads %d unless named\n", img.mat.cols,
              img.mat.rows, static_cast<long long>(frames()), g_recorded.size(), g_opencv_threads);
  std::printf("  (per decision: mean = time / decisions, p50 = median interval between decisions; latency: image out -> its\n"
              "   targets, graphs only; cores: CPU s / wall s of the process; steps: mean ms per decision of detector /\n"
              "   orient / headtail / to_grasps, the loop's own clock or the graph's per-node latency, last repetition)\n");
  std::printf("%-34s %8s %8s %8s %7s %7s %6s  %-27s %s\n", "run (same process, medians)", "ms mean", "ms p50", "latency", "fps", "cv",
              "cores", "steps ms", "boxes/oriented/heads/grasps");
  for (const char* name : {"BM_Binpick_PlainLoop", "BM_Binpick_PlainLoop_OpenCV2", "BM_Binpick_Graph1", "BM_Binpick_Graph2",
                           "BM_Binpick_Graph2_OneShot_OpenCV2"}) {
    if (!has(name)) continue;
    const auto& s = g_samples[name];
    char steps[64];
    std::snprintf(steps, sizeof steps, "%.1f / %.2f / %.2f / %.3f", s.stage_ms[0], s.stage_ms[1], s.stage_ms[2], s.stage_ms[3]);
    char lat[16] = "-";
    if (!s.latency_p50_ms.empty()) std::snprintf(lat, sizeof lat, "%.1f", median(s.latency_p50_ms));
    std::printf("%-34s %8.1f %8.1f %8s %7.1f %6.1f%% %6.2f  %-27s %d/%d/%d/%d\n", name + 3, 1e3 * t(name) / n, median(s.p50_ms), lat,
                n / t(name), cv_percent(s.seconds), median(s.cores), steps, s.totals.detections, s.totals.oriented, s.totals.heads,
                s.totals.targets);
  }
  if (has("BM_Binpick_ParallelCapacity") && has("BM_Binpick_PlainLoop"))
    std::printf("%-34s %7.2fx  %s\n", "machine: 2 loops on 2 threads / 1", 2 * t("BM_Binpick_PlainLoop") / t("BM_Binpick_ParallelCapacity"),
                "(2.00x = two free cores; the 2-thread graph is bounded by it)");
  // time ratio graph / loop per paired repetition (> 1: the graph is slower).
  auto ratio = [&](const char* graph_run, const char* loop_run, const char* label) {
    if (!has(graph_run) || !has(loop_run)) return;
    double cv = 0;
    const double r = graspflow::bench::paired_ratio(g_samples[graph_run].seconds, g_samples[loop_run].seconds, cv);
    std::printf("%-52s %7.3f %6.1f%%\n", label, r, cv);
  };
  ratio("BM_Binpick_Graph1", "BM_Binpick_PlainLoop", "time per decision graph (1 thread) / loop");
  ratio("BM_Binpick_Graph2", "BM_Binpick_PlainLoop", "time per decision graph (2 threads) / loop");
  ratio("BM_Binpick_Graph2_OneShot_OpenCV2", "BM_Binpick_PlainLoop_OpenCV2", "time per decision one-shot graph / loop, OpenCV 2");
  std::printf("goal ([UR10e-binpick]: YOLO > 1 s on CPU, orientation 0.15 s, ~1.2 s per decision): <= 100 ms per decision on 2 cores\n");
  if (has("BM_Binpick_Graph2_OneShot_OpenCV2")) {
    const double ms = median(g_samples["BM_Binpick_Graph2_OneShot_OpenCV2"].latency_p50_ms);
    std::printf("  one shot at a time, the arm waiting (Graph2_OneShot_OpenCV2 latency p50) %6.1f ms: %s\n", ms, ms <= 100 ? "met" : "NOT MET");
  }
  if (has("BM_Binpick_Graph2")) {
    const double ms = 1e3 * t("BM_Binpick_Graph2") / n;
    std::printf("  streaming, 2 threads (Graph2 ms mean per decision)                %6.1f ms: %s\n", ms, ms <= 100 ? "met" : "NOT MET");
  }
}

}  // namespace

int main(int argc, char** argv) {
  auto args = graspflow::bench::program_args(
      argc, argv,
      {{"--quick", graspflow::bench::switch_flag(g_quick)},
       {"--frames", {[](const char* v) { g_frames = std::max<std::int64_t>(1, std::atoll(v)); }}},
       {"--bins", {[](const char* v) { g_bins = std::max(1, std::atoi(v)); }}},
       {"--opencv-threads", {[](const char* v) { g_opencv_threads = std::max(1, std::atoi(v)); }}}});
  try {
    record_shots(g_quick ? std::min(g_bins, 2) : g_bins);  // before any clock starts
    check_camera_frame();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "binpick_bench: %s\n", e.what());
    return 1;
  }
  const int reps = g_quick ? 1 : 5;
  const graspflow::bench::BenchmarkList all = {
      {"BM_Binpick_PlainLoop", BM_Binpick_PlainLoop},
      {"BM_Binpick_PlainLoop_OpenCV2", BM_Binpick_PlainLoop_OpenCV2},
      {"BM_Binpick_Graph1", BM_Binpick_Graph1},
      {"BM_Binpick_Graph2", BM_Binpick_Graph2},
      {"BM_Binpick_Graph2_OneShot_OpenCV2", BM_Binpick_Graph2_OneShot_OpenCV2},
      {"BM_Binpick_ParallelCapacity", BM_Binpick_ParallelCapacity}};
  return graspflow::bench::run_manual_time(all, reps, g_current, args, print_table);
}
