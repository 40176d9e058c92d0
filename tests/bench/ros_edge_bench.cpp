// A 640x480 bgr8 image edge between two processes of a graph (ros_edge.yaml: the ros plugin's
// sender and receiver) against a plain roscpp publisher / subscriber pair sending the same images
// on the same private master, in one run: latency (receive time - stamp, system clock) at a paced
// 100 Hz, and throughput unpaced. Each configuration runs `--repeat` times, alternating, and the
// table gives every ratio, so one can see whether they are stable.
//
//   build/bin/ros_edge_bench [--frames 300] [--repeat 3]
#include <ros/ros.h>
#include <sensor_msgs/Image.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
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

struct Result {
  double latency_mean_ms = 0, latency_max_ms = 0, fps = 0;
  int received = 0;
};

// --plain-pub N PERIOD_MS / --plain-sub N OUT: one side of the plain pair (a process each, as
// the graph's two parts are).
int plain_pub(int n, double period_ms) {
  ros::init(ros::M_string(), "plain_pub", ros::init_options::AnonymousName | ros::init_options::NoSigintHandler);
  ros::NodeHandle nh;
  // Queues of all the frames: lossless, as the graph's `block` edge is.
  auto pub = nh.advertise<sensor_msgs::Image>("/plain/image", static_cast<std::uint32_t>(n));
  while (pub.getNumSubscribers() == 0 && ros::ok()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  sensor_msgs::Image img;
  img.width = 640, img.height = 480, img.encoding = "bgr8", img.step = 640 * 3;
  img.data.assign(640 * 480 * 3, 120);
  for (int i = 0; i < n && ros::ok(); ++i) {
    if (period_ms > 0 && i > 0) std::this_thread::sleep_for(std::chrono::microseconds(static_cast<int>(period_ms * 1000)));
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
    ros::spinOnce(), std::this_thread::sleep_for(std::chrono::microseconds(100));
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

Result plain(const std::string& self, int n, double period_ms, const std::string& tmp) {
  const std::string out = tmp + "/plain.json";
  const pid_t sub = spawn({self, "--plain-sub", std::to_string(n), out});
  const pid_t pub = spawn({self, "--plain-pub", std::to_string(n), std::to_string(period_ms)});
  wait_for(pub);
  wait_for(sub);
  nlohmann::json j;
  std::ifstream(out) >> j;
  Result r;
  const auto lat = j["latency"].get<std::vector<double>>();
  const auto arr = j["arrival"].get<std::vector<double>>();
  r.received = static_cast<int>(lat.size());
  for (double l : lat) r.latency_mean_ms += l / std::max<std::size_t>(1, lat.size()), r.latency_max_ms = std::max(r.latency_max_ms, l);
  if (arr.size() > 1) r.fps = static_cast<double>(arr.size() - 1) / (arr.back() - arr.front());
  return r;
}

Result graph(int n, double period_ms, const std::string& tmp) {
  const std::string report = tmp + "/sink.json";
  auto part = [&](const std::string& process, const std::string& rep) {
    return spawn({GRASPFLOW_CLI, "--plugin-path", GRASPFLOW_PLUGIN_DIR, "--plugin-path", GRASPFLOW_TEST_PLUGIN_DIR, "run",
                  GRASPFLOW_SOURCE_DIR "/tests/bench/ros_edge.yaml", "-q", "--process", process, "--report", rep,
                  "--set", "count=" + std::to_string(n), "--set", "period_ms=" + std::to_string(period_ms)});
  };
  const pid_t sink = part("sink", report);
  const pid_t cam = part("camera", tmp + "/camera.json");
  wait_for(cam);
  wait_for(sink);
  nlohmann::json j;
  std::ifstream(report) >> j;
  Result r;
  const auto& m = j["metrics"];
  r.received = m["latency_ms"]["count"].get<int>();
  r.latency_mean_ms = m["latency_ms"]["mean"].get<double>();
  r.latency_max_ms = m["latency_ms"]["max"].get<double>();
  const double span = m["arrival_s"]["max"].get<double>() - m["arrival_s"]["min"].get<double>();
  if (r.received > 1 && span > 0) r.fps = (r.received - 1) / span;
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 4 && std::string(argv[1]) == "--plain-pub") return plain_pub(std::stoi(argv[2]), std::stod(argv[3]));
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
  std::printf("%-22s %4s %9s %9s %9s %9s %9s %7s\n", "640x480 bgr8 edge", "run", "received", "lat ms", "max ms",
              "plain ms", "ratio", "");
  std::vector<double> lat_ratio, fps_ratio;
  for (int k = 0; k < repeat; ++k) {
    // Latency at 100 Hz: the link is not saturated, each image travels alone.
    const Result p = plain(self, frames, 10.0, tmp), g = graph(frames, 10.0, tmp);
    lat_ratio.push_back(g.latency_mean_ms / p.latency_mean_ms);
    std::printf("%-22s %4d %4d/%-4d %9.3f %9.2f %9.3f %8.2fx\n", "latency, 100 Hz", k + 1, g.received, p.received,
                g.latency_mean_ms, g.latency_max_ms, p.latency_mean_ms, lat_ratio.back());
    // Throughput unpaced, both lossless: the graph's edge with `block`, the plain pair with queues
    // of every frame.
    const Result pt = plain(self, frames, 0.0, tmp), gt = graph(frames, 0.0, tmp);
    fps_ratio.push_back(gt.fps / pt.fps);
    std::printf("%-22s %4d %4d/%-4d %9.1f %9s %9.1f %8.2fx  (frames/s)\n", "throughput, unpaced", k + 1, gt.received,
                pt.received, gt.fps, "", pt.fps, fps_ratio.back());
  }
  std::sort(lat_ratio.begin(), lat_ratio.end());
  std::sort(fps_ratio.begin(), fps_ratio.end());
  std::printf("median latency ratio (graph / plain roscpp pair): %.2fx (target <= 1.2x), range %.2f-%.2f\n",
              lat_ratio[lat_ratio.size() / 2], lat_ratio.front(), lat_ratio.back());
  std::printf("median throughput ratio (graph / plain): %.2fx, range %.2f-%.2f\n", fps_ratio[fps_ratio.size() / 2],
              fps_ratio.front(), fps_ratio.back());
  return 0;
}
