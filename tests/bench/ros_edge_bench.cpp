// A 640x480 bgr8 image edge between two processes of a graph (ros_edge.yaml: the ros plugin's
// sender and receiver) against a plain roscpp publisher / subscriber pair sending the same images
// on the same private master, in one run: latency (receive time - stamp, system clock) at a paced
// 100 Hz (mean of all frames, mean after the first 10 (`steady`), median), and throughput
// unpaced. Each configuration runs `--repeat` times, alternating, and the table gives every
// ratio, so one can see whether they are stable.
//
//   build/bin/ros_edge_bench [--frames 300] [--repeat 3]
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "ros_master.hpp"

namespace {

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

// Per-frame latencies, summarised. The first kWarmUp frames (connections settling, first
// allocations) are left out of `steady`; `mean` and `max` include them.
constexpr std::size_t kWarmUp = 10;
struct Result {
  double mean_ms = 0, steady_ms = 0, p50_ms = 0, p99_ms = 0, max_ms = 0, fps = 0;
  int received = 0;
};

void summarise(std::vector<double> lat, Result& r) {
  r.received = static_cast<int>(lat.size());
  if (lat.empty()) return;
  double sum = 0, steady = 0;
  for (std::size_t i = 0; i < lat.size(); ++i) {
    sum += lat[i];
    if (i >= kWarmUp) steady += lat[i];
  }
  r.mean_ms = sum / static_cast<double>(lat.size());
  r.steady_ms = lat.size() > kWarmUp ? steady / static_cast<double>(lat.size() - kWarmUp) : r.mean_ms;
  std::sort(lat.begin(), lat.end());
  r.p50_ms = lat[lat.size() / 2];
  r.p99_ms = lat[std::min(lat.size() - 1, lat.size() * 99 / 100)];
  r.max_ms = lat.back();
}

// --plain-pub N PERIOD_MS / --plain-sub N OUT: one side of the plain pair (a process each, as
// the graph's two parts are).
// Paced: image i goes at start_ns + i x period (system clock), a schedule shared with the graph.
void sleep_until_ns(std::int64_t t) {
  std::this_thread::sleep_until(std::chrono::system_clock::time_point(
      std::chrono::duration_cast<std::chrono::system_clock::duration>(std::chrono::nanoseconds(t))));
}

int plain_pub(int n, double period_ms, std::int64_t start_ns) {
  ros::init(ros::M_string(), "plain_pub", ros::init_options::AnonymousName | ros::init_options::NoSigintHandler);
  ros::NodeHandle nh;
  // Queues of all the frames: lossless, as the graph's `block` edge is.
  auto pub = nh.advertise<sensor_msgs::Image>("/plain/image", static_cast<std::uint32_t>(n));
  while (pub.getNumSubscribers() == 0 && ros::ok()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  sensor_msgs::Image img;
  img.width = 640, img.height = 480, img.encoding = "bgr8", img.step = 640 * 3;
  img.data.assign(640 * 480 * 3, 120);
  for (int i = 0; i < n && ros::ok(); ++i) {
    if (start_ns > 0) sleep_until_ns(start_ns + static_cast<std::int64_t>(period_ms * 1e6) * i);
    img.header.stamp.fromNSec(static_cast<std::uint64_t>(now_ns()));
    img.header.seq = static_cast<std::uint32_t>(i);
    pub.publish(img);
  }
  // roscpp has no flush: wait until the subscriber has gone (it leaves once it has them all).
  const auto t0 = std::chrono::steady_clock::now();
  while (pub.getNumSubscribers() > 0 && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(30))
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  return 0;
}

int plain_sub(int n, const std::string& out) {
  ros::init(ros::M_string(), "plain_sub", ros::init_options::AnonymousName | ros::init_options::NoSigintHandler);
  ros::NodeHandle nh;
  std::vector<double> latency, arrival;
  auto sub = nh.subscribe<sensor_msgs::Image>("/plain/image", static_cast<std::uint32_t>(n), [&](const sensor_msgs::ImageConstPtr& m) {
    const std::int64_t t = now_ns();
    latency.push_back(static_cast<double>(t - static_cast<std::int64_t>(m->header.stamp.toNSec())) * 1e-6);
    arrival.push_back(static_cast<double>(t) * 1e-9);
  }, ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  const auto t0 = std::chrono::steady_clock::now();
  while (ros::ok() && static_cast<int>(latency.size()) < n && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60))
    ros::getGlobalCallbackQueue()->callAvailable(ros::WallDuration(0.1));  // ros::spin(), until it has them all
  sub.shutdown();
  nlohmann::json j;
  j["latency"] = latency;
  j["arrival"] = arrival;
  std::ofstream(out) << j.dump();
  return 0;
}

pid_t spawn(const std::vector<std::string>& argv) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> a;
    for (const auto& s : argv) a.push_back(const_cast<char*>(s.c_str()));
    a.push_back(nullptr);
    execvp(a[0], a.data());
    _exit(127);
  }
  return pid;
}

int wait_for(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// One side of the comparison, started; collect() waits for it and reads what it measured.
struct Run {
  std::vector<pid_t> pids;
  std::function<Result()> read;
  Result collect() {
    for (pid_t p : pids) wait_for(p);
    return read();
  }
};

Run plain(const std::string& self, int n, double period_ms, std::int64_t start_ns, const std::string& tmp) {
  const std::string out = tmp + "/plain.json";
  Run run;
  run.pids.push_back(spawn({self, "--plain-sub", std::to_string(n), out}));
  run.pids.push_back(spawn({self, "--plain-pub", std::to_string(n), std::to_string(period_ms), std::to_string(start_ns)}));
  run.read = [out] {
    nlohmann::json j;
    std::ifstream(out) >> j;
    Result r;
    const auto arr = j["arrival"].get<std::vector<double>>();
    summarise(j["latency"].get<std::vector<double>>(), r);
    if (arr.size() > 1) r.fps = static_cast<double>(arr.size() - 1) / (arr.back() - arr.front());
    return r;
  };
  return run;
}

Run graph(int n, double period_ms, std::int64_t start_ns, const std::string& tmp) {
  const std::string report = tmp + "/sink.json", lat_file = tmp + "/sink_latency.txt";
  auto part = [&](const std::string& process, const std::string& rep) {
    return spawn({GRASPFLOW_CLI, "--plugin-path", GRASPFLOW_PLUGIN_DIR, "--plugin-path", GRASPFLOW_TEST_PLUGIN_DIR, "run",
                  GRASPFLOW_SOURCE_DIR "/tests/bench/ros_edge.yaml", "-q", "--process", process, "--report", rep,
                  "--set", "count=" + std::to_string(n), "--set", "period_ms=" + std::to_string(period_ms),
                  "--set", "start_ns=" + std::to_string(start_ns), "--set", "latency_file=" + lat_file});
  };
  Run run;
  run.pids.push_back(part("sink", report));
  run.pids.push_back(part("camera", tmp + "/camera.json"));
  run.read = [report, lat_file] {
    nlohmann::json j;
    std::ifstream(report) >> j;
    std::vector<double> lat;
    std::ifstream in(lat_file);
    for (double v; in >> v;) lat.push_back(v);
    Result r;
    summarise(lat, r);
    const auto& m = j["metrics"];
    const double span = m["arrival_s"]["max"].get<double>() - m["arrival_s"]["min"].get<double>();
    if (r.received > 1 && span > 0) r.fps = (r.received - 1) / span;
    return r;
  };
  return run;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 5 && std::string(argv[1]) == "--plain-pub") return plain_pub(std::stoi(argv[2]), std::stod(argv[3]), std::stoll(argv[4]));
  if (argc >= 4 && std::string(argv[1]) == "--plain-sub") return plain_sub(std::stoi(argv[2]), argv[3]);
  int frames = 300, repeat = 3;
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::string(argv[i]) == "--frames") frames = std::stoi(argv[++i]);
    else if (std::string(argv[i]) == "--repeat") repeat = std::stoi(argv[++i]);
  }
  graspflow::test_support::RosMaster master;
  std::string why;
  if (!master.start(why)) {
    std::cerr << "ros_edge_bench: " << why << "\n";
    return 1;
  }
  const std::string self = argv[0], tmp = master.home();
  std::printf("%-20s %3s %9s | %27s | %27s | %s\n", "640x480 bgr8 edge", "run", "received", "graph ms: mean steady p50",
              "plain ms: mean steady p50", "ratio: mean steady p50");
  std::vector<double> mean_ratio, steady_ratio, p50_ratio, fps_ratio;
  bool lost = false;
  for (int k = 0; k < repeat; ++k) {
    // Latency at 100 Hz, both at once on one schedule, the graph's images half a period after the
    // plain pair's: each image travels alone (a transfer takes about 1 ms of the 10), and both
    // meet the same state of the machine, which on a shared 2-core machine varies from run to
    // run by more than the difference measured. The first image goes 4 s after the start, when
    // both have connected.
    const std::int64_t start = now_ns() + 4'000'000'000LL;
    Run plain_run = plain(self, frames, 10.0, start, tmp), graph_run = graph(frames, 10.0, start + 5'000'000, tmp);
    const Result p = plain_run.collect(), g = graph_run.collect();
    mean_ratio.push_back(g.mean_ms / p.mean_ms);
    steady_ratio.push_back(g.steady_ms / p.steady_ms);
    p50_ratio.push_back(g.p50_ms / p.p50_ms);
    std::printf("%-20s %3d %4d/%-4d | %8.3f %8.3f %8.3f  | %8.3f %8.3f %8.3f  | %5.2fx %5.2fx %5.2fx   (graph max %.1f, p99 %.2f; plain max %.1f, p99 %.2f)\n",
                "latency, 100 Hz", k + 1, g.received, p.received, g.mean_ms, g.steady_ms, g.p50_ms, p.mean_ms, p.steady_ms,
                p.p50_ms, mean_ratio.back(), steady_ratio.back(), p50_ratio.back(), g.max_ms, g.p99_ms, p.max_ms, p.p99_ms);
    // Throughput unpaced, both lossless: the graph's edge with `block`, the plain pair with queues
    // of every frame.
    const Result pt = plain(self, frames, 0.0, 0, tmp).collect(), gt = graph(frames, 0.0, 0, tmp).collect();
    fps_ratio.push_back(gt.fps / pt.fps);
    for (const Result* r : {&p, &g, &pt, &gt}) lost = lost || r->received != frames;
    std::printf("%-20s %3d %4d/%-4d | %17.1f f/s | %17.1f f/s | %5.2fx\n", "throughput, unpaced", k + 1, gt.received,
                pt.received, gt.fps, pt.fps, fps_ratio.back());
  }
  // Both edges are lossless (`block`, and queues of every frame): a missing frame is a failure.
  if (lost) std::printf("FAILED: frames were lost (see received)\n");
  auto range = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    char b[64];
    std::snprintf(b, sizeof b, "%.2fx (range %.2f-%.2f)", v[v.size() / 2], v.front(), v.back());
    return std::string(b);
  };
  std::printf("latency ratio, graph / plain roscpp pair (target <= 1.2x), median over runs: mean %s, steady %s, p50 %s\n",
              range(mean_ratio).c_str(), range(steady_ratio).c_str(), range(p50_ratio).c_str());
  std::printf("throughput ratio, graph / plain, median over runs: %s\n", range(fps_ratio).c_str());
  return lost ? 1 : 0;
}
