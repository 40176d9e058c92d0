#include "board_motion.hpp"

#include <cmath>
#include <random>
#include <stdexcept>

namespace graspflow::sim {

BoardMotion::BoardMotion(std::shared_ptr<World> world, const BoardMotionOptions& o) : world_(std::move(world)), options_(o) {
  const int body = world_->body_id(o.body);
  if (body < 0) throw std::invalid_argument("the scene has no body '" + o.body + "' (a mocap body holding the board)");
  mocap_ = world_->model()->body_mocapid[body];
  if (mocap_ < 0) throw std::invalid_argument("body '" + o.body + "' is not a mocap body (mocap=\"true\"): it cannot be moved");
  if (o.count < 1 || !(o.hold > 0)) throw std::invalid_argument("sim_board_motion: count >= 1 and hold > 0 are needed");
  std::mt19937 rng(o.seed);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < o.count; ++i) {
    const Eigen::Vector3d c = o.center + o.spread * Eigen::Vector3d(u(rng), u(rng), u(rng));
    // The board's normal (its local -z: the printed side is +z's opposite for MuJoCo's box top
    // face, so the front is local +z) points at `facing`, then turns by up to max_tilt about a
    // random axis in the board's plane, and spins about the normal by up to 30 deg.
    const Eigen::Vector3d n = (o.facing - c).normalized();
    const Eigen::Quaterniond face = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), n);
    const double a = u(rng) * M_PI;
    const Eigen::Vector3d in_plane = face * Eigen::Vector3d(std::cos(a), std::sin(a), 0);
    const Eigen::AngleAxisd tilt(std::abs(u(rng)) * o.max_tilt * M_PI / 180, in_plane);
    const Eigen::AngleAxisd spin(u(rng) * 30 * M_PI / 180, n);
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = (tilt * spin * face).toRotationMatrix();
    T.translation() = c;
    poses_.push_back(T);
  }
  controller_ = world_->add_controller([this](const mjModel*, mjData* d, double t) {
    const Eigen::Isometry3d T = pose_at(t);
    const Eigen::Quaterniond q(T.linear());
    for (int k = 0; k < 3; ++k) d->mocap_pos[3 * mocap_ + k] = T.translation()[k];
    d->mocap_quat[4 * mocap_ + 0] = q.w();
    d->mocap_quat[4 * mocap_ + 1] = q.x();
    d->mocap_quat[4 * mocap_ + 2] = q.y();
    d->mocap_quat[4 * mocap_ + 3] = q.z();
  });
}

BoardMotion::~BoardMotion() {
  if (controller_ >= 0) world_->remove_controller(controller_);
}

Eigen::Isometry3d BoardMotion::pose_at(double t) const {
  const auto i = static_cast<std::size_t>(std::max(0.0, std::floor(t / options_.hold))) % poses_.size();
  return poses_[i];
}

}  // namespace graspflow::sim
