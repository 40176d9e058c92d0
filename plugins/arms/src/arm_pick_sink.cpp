// arm_pick_sink: the one arm sink. Takes grasp targets, runs a pick strategy (a resource:
// top_pick, ...) on an arm and a gripper (resources: ideal_arm / sim_arm / ur_arm / rt100_arm,
// ideal_gripper / sim_gripper / robotiq_2f85 / rt100_gripper) and reports the arm's state. Stale targets, targets in another frame
// and targets after the last pick move nothing.
//
//   resources:
//     ur5:     {type: sim_arm, params: {world: world, model: ur5}}
//     gripper: {type: sim_gripper, params: {world: world, model: robotiq_2f85}}
//     pick:    {type: top_pick, params: {pregrasp_height: 0.27}}
//   nodes:
//     arm: {type: arm_pick_sink, params: {arm: ur5, gripper: gripper, strategy: pick}}
//   edges:
//     - {from: locate.targets, to: arm.target, queue: 1, policy: latest}
#include <cmath>
#include <cstdio>

#include "graspflow/plugin.hpp"
#include "graspflow/types/grasp_targets.hpp"
#include "onrobot_rg6.hpp"
#include "pick_strategy.hpp"
#include "resources.hpp"

namespace gf = graspflow;
namespace arms = graspflow::arms;

namespace {

class ArmPickSink : public gf::Node {
 public:
  static gf::Contract describe() {
    gf::Contract c("Runs a pick strategy on an arm + gripper for each fresh grasp target; emits the arm's state");
    c.input<gf::GraspTargets>("target", "grasp targets in the robot base frame, best first");
    c.output<gf::ArmState>("state", "the arm after each target (joints, TCP, gripper, holding)");
    c.required_resource<arms::ArmBackend>("arm", "the arm (ideal_arm, sim_arm, ur_arm, rt100_arm)");
    c.required_resource<arms::GripperBackend>("gripper", "its gripper (ideal_gripper, sim_gripper, robotiq_2f85, rt100_gripper)");
    c.required_resource<arms::PickStrategy>("strategy", "what to do with a target (top_pick, servo_pick, station_pick)");
    c.param<std::string>("base_frame", "base_link", "frame the targets must be in (empty frame_id: assumed)");
    c.param<double>("max_age", 2.0, "s: targets older than this are ignored (0: never)").at_least(0);
    c.param<std::string>("clock", "auto",
                         "age targets against the stream (timestamps + motion time) or the system clock; auto: the "
                         "system clock for a real arm, the stream for a simulated or ideal one")
        .one_of({"auto", "stream", "system"});
    c.param<int>("max_grasps", 1, "picks per run (0: no limit); later targets are ignored").at_least(0);
    c.param<int>("candidates", 1,
                 "targets of a frame offered to the strategy in order until one is not rejected (a target it cannot "
                 "plan, or one it refuses for now, moves nothing; the next one is tried)")
        .range(1, 100);
    return c;
  }

  void start(gf::NodeContext& ctx) override {
    arm_ = ctx.shared_resource<arms::ArmBackend>("arm");
    gripper_ = ctx.shared_resource<arms::GripperBackend>("gripper");
    strategy_ = ctx.shared_resource<arms::PickStrategy>("strategy");
    cell_ = std::make_unique<arms::PickCell>(arms::PickCell{*arm_, *gripper_, [&ctx] { return ctx.stop_requested(); }});
    strategy_->prepare(*cell_);
    ctx.log(gf::LogLevel::Debug, "arm '" + arm_->name() + "' (" + arm_->model().name + "), gripper '" + gripper_->name() +
                                     "', strategy '" + strategy_->name() + "' ready");
  }

  void process(gf::NodeContext& ctx) override {
    const gf::Params& p = ctx.params();
    const gf::Timestamp ts = ctx.timestamp();
    const std::string clock = p.get<std::string>("clock");
    const bool system_clock = clock == "system" || (clock == "auto" && arm_->real_time());
    const gf::Timestamp now = system_clock ? arms::ArmBackend::system_now_ns() : std::max(stream_now_, ts);
    stream_now_ = std::max(stream_now_, ts);
    const auto& targets = ctx.in<gf::GraspTargets>("target");
    const std::string base = p.get<std::string>("base_frame");
    const int max_grasps = p.get<int>("max_grasps");
    // The stop flag reads this invocation's context.
    cell_->should_stop = [&ctx] { return ctx.stop_requested(); };

    if (max_grasps > 0 && grasps_ >= max_grasps) {
      // Once at Info: a source keeps sending targets after the pick, one line per frame is noise.
      ctx.log(said_done_ ? gf::LogLevel::Debug : gf::LogLevel::Info,
              "already picked " + std::to_string(grasps_) + " time(s): targets ignored");
      said_done_ = true;
    } else if (arms::is_stale(ts, now, p.get<double>("max_age"))) {
      ctx.record("arm_stale", 1);
      ctx.log(gf::LogLevel::Warn, "target at t=" + std::to_string(ts) + " ns is " + std::to_string((now - ts) / 1e9) +
                                      " s old (max_age " + std::to_string(p.get<double>("max_age")) + " s): ignored");
    } else if (targets.targets.empty()) {
      ctx.log(gf::LogLevel::Debug, "no targets");
      // A strategy waiting for something to be seen may give up (station_pick's station_timeout).
      const arms::PickResult r = strategy_->on_idle(*cell_, ts);
      stream_now_ += static_cast<gf::Timestamp>(r.motion_time * 1e9);
      if (r.status != arms::PickResult::Status::Ignored) report(ctx, "no target", r);
    } else if (!targets.frame_id.empty() && !base.empty() && targets.frame_id != base) {
      reject(ctx, "targets are in frame '" + targets.frame_id + "', this arm takes '" + base + "'; nothing was sent");
    } else {
      // The first candidate the strategy does not reject is taken; the ones before it moved nothing.
      const std::size_t n = std::min(targets.targets.size(), static_cast<std::size_t>(p.get<int>("candidates")));
      for (std::size_t k = 0; k < n; ++k) {
        const gf::GraspTarget& t = targets.targets[k];
        {
          const Eigen::Vector3d p = t.pose.translation(), x = t.pose.linear().col(0);
          char at[200];
          std::snprintf(at, sizeof at, "target '%s' at (%.4f, %.4f, %.4f) m, x axis at %.1f deg, width %.3f m (t=%.3f s)",
                        t.object_id.c_str(), p.x(), p.y(), p.z(), std::atan2(x.y(), x.x()) * 180 / M_PI, t.width, ts * 1e-9);
          ctx.log(gf::LogLevel::Debug, at);
        }
        const arms::PickResult r = strategy_->on_target(*cell_, {t.pose, t.approach, t.width, t.object_id, ts});
        stream_now_ += static_cast<gf::Timestamp>(r.motion_time * 1e9);
        const std::string what = "target '" + t.object_id + "'";
        if (r.status == arms::PickResult::Status::Rejected && k + 1 < n) {
          ctx.record("arm_rejected_candidate", 1);
          ctx.log(gf::LogLevel::Debug, what + " (candidate " + std::to_string(k + 1) + " of " + std::to_string(n) +
                                           "): " + r.message + "; the next one is tried");
          continue;
        }
        report(ctx, what, r);
        break;
      }
    }
    emit_state(ctx);
  }

  void stop(gf::NodeContext&) override {
    // Whatever ended the run, the arm and the gripper are left stopped.
    if (arm_) arm_->stop();
    if (gripper_) gripper_->stop();
  }

 private:
  void report(gf::NodeContext& ctx, const std::string& what, const arms::PickResult& r) {
    using S = arms::PickResult::Status;
    if (r.status == S::Rejected) {
      reject(ctx, what + ": " + r.message);
    } else if (r.status == S::Ignored) {
      ctx.record("arm_stale", 1);
      ctx.log(gf::LogLevel::Debug, what + ": " + r.message);
    } else if (r.status == S::Stopped) {
      ctx.log(gf::LogLevel::Warn, what + ": " + r.message);
    } else {
      if (r.motion_time > 0) ctx.record("arm_motion_s", r.motion_time);
      if (r.status == S::Running) ctx.log(gf::LogLevel::Debug, what + ": " + r.message);
      if (r.status == S::Done) {
        ++grasps_;
        ctx.record("grasp_attempts", 1);
        ctx.record("grasp_holding", r.holding ? 1 : 0);
        ctx.log(gf::LogLevel::Info, what + ": " + r.message);
      }
    }
  }
  void reject(gf::NodeContext& ctx, const std::string& why) {
    ctx.record("arm_rejected", 1);
    ctx.log(gf::LogLevel::Warn, why);
  }
  void emit_state(gf::NodeContext& ctx) {
    const arms::JointState js = arm_->joint_state();
    const arms::GripperStatus g = gripper_->status();
    gf::ArmState s;
    s.q.assign(js.q.data(), js.q.data() + js.q.size());
    s.qd.assign(js.qd.data(), js.qd.data() + js.qd.size());
    s.tcp = arm_->model().fk(js.q);
    s.gripper_width = g.width;
    s.moving = js.moving;
    s.holding = g.holding();
    s.frame_id = ctx.params().get<std::string>("base_frame");
    ctx.emit("state", s);
  }

  std::shared_ptr<arms::ArmBackend> arm_;
  std::shared_ptr<arms::GripperBackend> gripper_;
  std::shared_ptr<arms::PickStrategy> strategy_;
  std::unique_ptr<arms::PickCell> cell_;
  gf::Timestamp stream_now_ = 0;
  int grasps_ = 0;
  bool said_done_ = false;
};

}  // namespace

GRASPFLOW_PLUGIN("arms", "0.2.0", GRASPFLOW_NODE(ArmPickSink, "arm_pick_sink"),
                 GRASPFLOW_RESOURCE(arms::IdealArmResource, "ideal_arm"), GRASPFLOW_RESOURCE(arms::UrArmResource, "ur_arm"),
                 GRASPFLOW_RESOURCE(arms::IdealGripperResource, "ideal_gripper"),
                 GRASPFLOW_RESOURCE(arms::Robotiq2f85Resource, "robotiq_2f85"),
                 GRASPFLOW_RESOURCE(arms::OnRobotRg6Resource, "onrobot_rg6"),
                 GRASPFLOW_RESOURCE(arms::Rt100ArmResource, "rt100_arm"),
                 GRASPFLOW_RESOURCE(arms::Rt100GripperResource, "rt100_gripper"),
                 GRASPFLOW_RESOURCE(arms::TopPickResource, "top_pick"),
                 GRASPFLOW_RESOURCE(arms::ServoPickResource, "servo_pick"),
                 GRASPFLOW_RESOURCE(arms::StationPickResource, "station_pick"))
