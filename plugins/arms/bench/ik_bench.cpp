// Microseconds per UR closed-form IK call (all 8 solutions; and the nearest-solution choice
// with unwrapping and the FK check), over random reachable UR5 poses.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "ik.hpp"

namespace {

using graspflow::arms::JointVector;

std::vector<Eigen::Isometry3d> random_poses(const graspflow::arms::RobotModel& m, int n) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-3.14159, 3.14159);
  std::vector<Eigen::Isometry3d> poses;
  for (int i = 0; i < n; ++i) {
    JointVector q(6);
    for (int j = 0; j < 6; ++j) q[j] = u(rng);
    poses.push_back(m.fk(q));
  }
  return poses;
}

void BM_UrIkAllSolutions(benchmark::State& state) {
  const graspflow::arms::UrIkSolver ik(graspflow::arms::ur5());
  const auto poses = random_poses(ik.model(), 1024);
  double out[8][6];
  std::size_t i = 0;
  for (auto _ : state) {
    const Eigen::Matrix4d T = poses[i++ % poses.size()].matrix();
    benchmark::DoNotOptimize(ik.solve_flange(T, 0.0, out, nullptr));
  }
}
BENCHMARK(BM_UrIkAllSolutions)->Unit(benchmark::kMicrosecond);

void BM_UrIkNearest(benchmark::State& state) {
  const graspflow::arms::UrIkSolver ik(graspflow::arms::ur5());
  const auto poses = random_poses(ik.model(), 1024);
  const JointVector ref = JointVector::Zero(6);
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(ik.nearest(poses[i++ % poses.size()], ref));
}
BENCHMARK(BM_UrIkNearest)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
