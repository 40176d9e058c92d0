// wam_arm and barrett_hand (src/wam_arm.hpp, src/barrett_hand.hpp) against a fake wam_node
// (fake_wam/fake_wam_node.py, rospy) on a private master; the message types checked against
// barrett-ros-pkg's published MD5 sums.
#include <nlohmann/json.hpp>
#include <std_srvs/Empty.h>
#include <wam_msgs/RTJointPos.h>
#include <wam_srvs/BHandFingerPos.h>
#include <wam_srvs/BHandSpreadPos.h>
#include <wam_srvs/Hold.h>
#include <wam_srvs/JointMove.h>

#include <fstream>
#include <thread>

#include "arm_params.hpp"
#include "barrett_hand.hpp"
#include "ros_fixture.hpp"
#include "wam_arm.hpp"

namespace graspflow::rostest {
namespace {

using arms::JointTrajectory;
using arms::JointVector;
using nlohmann::json;
using rosnode::wam::BarrettHand;
using rosnode::wam::BarrettHandConfig;
using rosnode::wam::WamArm;
using rosnode::wam::WamArmConfig;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

class WamTest : public RosTest {
 protected:
  RosPeer& fake(std::vector<std::string> extra = {}) {
    record_ = master_.home() + "/fake_wam_" + std::to_string(++fakes_) + ".jsonl";
    std::vector<std::string> argv = {GRASPFLOW_WAM_PYTHON, GRASPFLOW_WAM_FAKE, "--types", GRASPFLOW_WAM_FAKE_TYPES, "--record", record_};
    argv.insert(argv.end(), extra.begin(), extra.end());
    RosPeer& p = peer(argv);
    EXPECT_TRUE(p.wait_output("fake wam_node ready", 15s)) << p.output();
    return p;
  }
  // What the fake received, in order: one JSON object per command.
  std::vector<json> recorded(const std::string& key, const std::string& value) const {
    std::vector<json> out;
    std::ifstream in(record_);
    for (std::string line; std::getline(in, line);) {
      if (line.empty()) continue;
      const json j = json::parse(line, nullptr, false);
      if (!j.is_discarded() && j.value(key, std::string()) == value) out.push_back(j);
    }
    return out;
  }
  std::vector<json> services() const {
    std::vector<json> out;
    std::ifstream in(record_);
    for (std::string line; std::getline(in, line);) {
      const json j = json::parse(line, nullptr, false);
      if (!j.is_discarded() && j.contains("service")) out.push_back(j);
    }
    return out;
  }
  static std::unique_ptr<WamArm> arm(WamArmConfig c = {}) {
    const arms::RobotModel m = arms::barrett_wam();
    return std::make_unique<WamArm>(arms::MotionGuard(m, arms::SafetyLimits::of(m)), arms::make_ik_solver(m), c);
  }
  static JointTrajectory joint_motion(const WamArm& a, const JointVector& from, const JointVector& to, double scale) {
    const auto& l = a.guard().limits();
    return a.guard().fit({from, to}, from, l.max_velocity * scale, l.max_acceleration * scale, 0.02);
  }

  std::string record_;
  int fakes_ = 0;
};

// Distance of q from the polyline of the trajectory's samples, and the path parameter there
// (segment index + fraction), which must not go backwards along a stream.
std::pair<double, double> on_path(const JointTrajectory& traj, const JointVector& q) {
  double best = 1e9, where = 0;
  for (std::size_t k = 0; k + 1 < traj.q.size(); ++k) {
    const JointVector d = traj.q[k + 1] - traj.q[k];
    const double len2 = d.squaredNorm();
    const double a = len2 > 0 ? std::clamp((q - traj.q[k]).dot(d) / len2, 0.0, 1.0) : 0.0;
    const double dist = (traj.q[k] + a * d - q).norm();
    if (dist < best - 1e-12) best = dist, where = static_cast<double>(k) + a;
  }
  return {best, where};
}

JointVector joints_of(const json& j, const char* key) {
  const auto v = j.at(key).get<std::vector<double>>();
  return Eigen::Map<const Eigen::VectorXd>(v.data(), Eigen::Index(v.size()));
}

// The definitions published by barrett-ros-pkg (wam_common/wam_msgs, wam_common/wam_srvs) and the
// MD5 sums in its generated client files: a roscpp peer of the real wam_node must agree on both.
TEST(WamMessages, MatchBarrettRosPkg) {
  namespace mt = ros::message_traits;
  namespace st = ros::service_traits;
  EXPECT_STREQ(mt::DataType<wam_msgs::RTJointPos>::value(), "wam_msgs/RTJointPos");
  EXPECT_STREQ(mt::MD5Sum<wam_msgs::RTJointPos>::value(), "6db71b8c4d3c870c701b3f89e85b7a36");
  EXPECT_STREQ(mt::Definition<wam_msgs::RTJointPos>::value(), "float32[] joints\nfloat32[] rate_limits\n");
  EXPECT_STREQ(st::DataType<wam_srvs::JointMove>::value(), "wam_srvs/JointMove");
  EXPECT_STREQ(st::MD5Sum<wam_srvs::JointMove>::value(), "e2a0e438b445b98def0f0ba6a2a85f58");
  EXPECT_STREQ(st::DataType<wam_srvs::Hold>::value(), "wam_srvs/Hold");
  EXPECT_STREQ(st::MD5Sum<wam_srvs::Hold>::value(), "797a139a4299aebd587b00a7001c67f7");
  EXPECT_STREQ(st::DataType<wam_srvs::BHandFingerPos>::value(), "wam_srvs/BHandFingerPos");
  EXPECT_STREQ(st::MD5Sum<wam_srvs::BHandFingerPos>::value(), "b8c122f38450d0302ba1a30c9c588995");
  EXPECT_STREQ(st::DataType<wam_srvs::BHandSpreadPos>::value(), "wam_srvs/BHandSpreadPos");
  EXPECT_STREQ(st::MD5Sum<wam_srvs::BHandSpreadPos>::value(), "718158cfca4f89c6952f799c53697f42");
  EXPECT_STREQ(st::MD5Sum<std_srvs::Empty>::value(), "d41d8cd98f00b204e9800998ecf8427e");
  // The fixed-size finger array of the real service (float32[3]), not a vector.
  EXPECT_EQ(wam_srvs::BHandFingerPos::Request().radians.size(), 3u);
}

TEST(BarrettWidth, AngleAndWidthInvertEachOther) {
  using namespace rosnode::wam;
  for (double w : {0.0, 0.03, 0.0425, 0.1, 0.2}) EXPECT_NEAR(width_of_angles(angle_for_width(w), angle_for_width(w)), w, 1e-9);
  EXPECT_GT(angle_for_width(0.02), angle_for_width(0.1));  // closing = larger angle
  EXPECT_NEAR(angle_for_width(1.0), 0.0, 1e-12);             // wider than the flat hand: fully open
}

TEST_F(WamTest, GuardedMotionReachesItsGoalAlongTheGuardedPath) {
  fake();
  auto a = arm();
  const arms::JointState s0 = a->joint_state();
  JointVector goal = s0.q;
  goal[0] += 0.4, goal[3] -= 0.3, goal[6] += 0.5;
  const JointTrajectory traj = joint_motion(*a, s0.q, goal, 0.5);
  a->execute(traj);
  a->wait_motion(traj.duration() + 5);
  const arms::JointState s1 = a->joint_state();
  EXPECT_LT((s1.q - goal).cwiseAbs().maxCoeff(), 0.01);
  EXPECT_FALSE(s1.moving);

  std::this_thread::sleep_for(300ms);  // the last messages may still be on their way into the record
  const auto commands = recorded("topic", "jnt_pos_cmd");
  // Streamed at 125 Hz; a loaded machine may drop some (the publisher keeps only the newest: a
  // late reference is worth nothing), never add any.
  ASSERT_GE(commands.size(), static_cast<std::size_t>(traj.duration() * 125 * 0.5));
  EXPECT_LE(commands.size(), a->commands_published());
  const JointVector vmax = a->guard().limits().max_velocity;
  double last = -1;
  for (const json& c : commands) {
    const JointVector q = joints_of(c, "joints"), rl = joints_of(c, "rate_limits");
    const auto [dist, where] = on_path(traj, q);
    EXPECT_LT(dist, 1e-5) << "off the guarded path: " << c.dump();
    EXPECT_GE(where, last - 1e-6) << "backwards along the path: " << c.dump();
    last = std::max(last, where);
    EXPECT_TRUE(a->model().within_limits(q, 1e-6)) << c.dump();
    EXPECT_LT((rl - vmax).cwiseAbs().maxCoeff(), 1e-5) << "rate limits are not the guard's velocity limits";
  }
  EXPECT_LT((joints_of(commands.back(), "joints") - goal).cwiseAbs().maxCoeff(), 1e-5);
  a->stop();
  const auto holds = recorded("service", "hold_joint_pos");
  ASSERT_EQ(holds.size(), 1u);
  EXPECT_TRUE(holds[0].at("hold").get<bool>());

  // Straight on after the hold: back to the start (the stream waits out wam_node's real-time
  // timeout, or the node would still be holding and ignore it at first).
  const std::size_t before = commands.size();
  a->move_to(s0.q, 0.5, 0.02);
  a->wait_motion(10);
  EXPECT_LT((a->joint_state().q - s0.q).cwiseAbs().maxCoeff(), 0.01);
  EXPECT_GT(recorded("topic", "jnt_pos_cmd").size(), before);
}

TEST_F(WamTest, TrajectoryOutsideJointLimitsIsRefusedWithNothingPublished) {
  fake();
  auto a = arm();
  const arms::JointState s0 = a->joint_state();
  JointVector near_limit = s0.q;
  near_limit[0] = 2.5;  // wam_j1: +-2.6 rad
  JointTrajectory traj = joint_motion(*a, s0.q, near_limit, 1.0);
  for (auto& q : traj.q) q[0] = s0.q[0] + (q[0] - s0.q[0]) * 1.2;  // the same motion, past the limit at its end
  EXPECT_THROW(a->execute(traj), arms::GuardError);
  JointVector beyond = s0.q;
  beyond[1] = 2.3;  // wam_j2: +-2.0 rad
  EXPECT_THROW(a->move_to(beyond, 0.5, 0.02), arms::GuardError);
  EXPECT_FALSE(a->faulted());
  std::this_thread::sleep_for(300ms);
  EXPECT_EQ(a->commands_published(), 0u);
  EXPECT_TRUE(recorded("topic", "jnt_pos_cmd").empty());
  EXPECT_FALSE(a->joint_state().moving);
}

TEST_F(WamTest, KillingWamNodeMidMotionFaultsTheBackend) {
  RosPeer& node = fake();
  auto a = arm();
  const arms::JointState s0 = a->joint_state();
  JointVector goal = s0.q;
  goal[0] += 1.0;
  const JointTrajectory traj = joint_motion(*a, s0.q, goal, 0.3);
  ASSERT_GT(traj.duration(), 2.0);
  a->execute(traj);
  std::this_thread::sleep_for(600ms);
  node.kill_now();
  const auto killed = Clock::now();
  std::string why;
  try {
    a->wait_motion(traj.duration() + 5);
    ADD_FAILURE() << "the motion finished without its wam_node";
  } catch (const arms::BackendError& e) {
    why = e.what();
  }
  EXPECT_LT(since(killed), 1.5) << why;
  EXPECT_NE(why.find("wam_node"), std::string::npos) << why;
  EXPECT_NE(why.find("/wam/joint_states"), std::string::npos) << why;
  EXPECT_NE(why.find(master_.uri()), std::string::npos) << why;
  EXPECT_TRUE(a->faulted());
  const std::uint64_t sent = a->commands_published();
  try {
    a->execute(traj);
    ADD_FAILURE() << "a faulted arm took a command";
  } catch (const arms::BackendError& e) {
    EXPECT_NE(std::string(e.what()).find("faulted"), std::string::npos) << e.what();
  }
  EXPECT_THROW(a->move_to(s0.q, 0.5, 0.02), arms::BackendError);
  std::this_thread::sleep_for(100ms);
  EXPECT_EQ(a->commands_published(), sent) << "nothing is resent";
  a->stop();  // never throws, wam_node or not
}

TEST_F(WamTest, InterruptedWaitHoldsTheArmWithoutAFault) {
  fake();
  auto a = arm();
  const arms::JointState s0 = a->joint_state();
  JointVector goal = s0.q;
  goal[0] += 1.0;
  const JointTrajectory traj = joint_motion(*a, s0.q, goal, 0.3);
  a->execute(traj);
  const auto start = Clock::now();
  EXPECT_THROW(a->wait_motion(traj.duration() + 5, [&] { return since(start) > 0.5; }), arms::MotionInterrupted);
  EXPECT_FALSE(a->faulted());
  ASSERT_EQ(recorded("service", "hold_joint_pos").size(), 1u);
  const std::uint64_t sent = a->commands_published();
  std::this_thread::sleep_for(300ms);
  EXPECT_EQ(a->commands_published(), sent) << "the stream ended with the stop";
  const arms::JointState held = a->joint_state();
  EXPECT_FALSE(held.moving);
  EXPECT_GT(std::abs(held.q[0] - goal[0]), 0.3) << "stopped on the way, not at the goal";
}

TEST_F(WamTest, NoJointStatesAtStartIsAClearErrorWithinTheTimeout) {
  WamArmConfig c;
  c.connect_timeout_s = 1.0;
  for (const bool with_fake : {false, true}) {
    if (with_fake) fake({"--silent"});
    const auto start = Clock::now();
    std::string why;
    try {
      arm(c);
      ADD_FAILURE() << "connected without joint states";
    } catch (const arms::BackendError& e) {
      why = e.what();
    }
    EXPECT_LT(since(start), 2.5) << why;
    EXPECT_NE(why.find("/wam/joint_states"), std::string::npos) << why;
    EXPECT_NE(why.find(master_.uri()), std::string::npos) << why;
    EXPECT_NE(why.find("wam_node"), std::string::npos) << why;
    EXPECT_NE(why.find(with_fake ? "advertised, but silent" : "nobody publishes it"), std::string::npos) << why;
  }
}

// ------------------------------------------------------------------ the hand
BarrettHandConfig hand_config(double spread) {
  BarrettHandConfig h;
  h.spread = spread;
  return h;
}

TEST_F(WamTest, HandSpreadsClosesAndOpensTheFakesFingers) {
  fake();
  BarrettHand hand(arms::gripper_limits("barrett_hand"), hand_config(0.6));
  rosnode::wam::JointStateWatch fingers(rosnode::RosConnection::acquire(3)->handle(), "/bhand/joint_states");
  EXPECT_FALSE(hand.status().object_detected());

  hand.move({0.05, 0.1, 20});
  hand.wait(5);
  const double angle = rosnode::wam::angle_for_width(0.05);
  auto f = fingers.wait_after(fingers.latest() ? fingers.latest()->count : 0, 2);
  ASSERT_TRUE(f);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(f->position[static_cast<std::size_t>(i)], angle, 1e-3) << "finger " << i + 1;
  EXPECT_NEAR(f->position[3], 0.6, 1e-3) << "spread";
  EXPECT_NEAR(f->position[4], angle * 0.84 / 2.44, 1e-3) << "outer link of finger 1";
  arms::GripperStatus g = hand.status();
  EXPECT_NEAR(g.width, 0.05, 1e-3);
  EXPECT_FALSE(g.moving);
  EXPECT_FALSE(g.object_detected());

  hand.move({0.2, 0.1, 20});  // the largest width: open_grasp
  hand.wait(5);
  g = hand.status();
  EXPECT_NEAR(g.width, 0.2, 1e-9) << "fully open, reported at the hand's largest width";
  EXPECT_FALSE(g.object_detected());

  std::vector<std::string> order;
  for (const json& s : services()) order.push_back(s.at("service").get<std::string>());
  ASSERT_EQ(order, (std::vector<std::string>{"spread_pos", "finger_pos", "open_grasp"}));
  const auto calls = services();
  EXPECT_NEAR(calls[0].at("radians").get<double>(), 0.6, 1e-6);
  for (double r : calls[1].at("radians").get<std::vector<double>>()) EXPECT_NEAR(r, angle, 1e-6);
}

TEST_F(WamTest, HandClosingOnAnObjectReportsContact) {
  fake({"--object-angle", "1.2"});
  BarrettHand hand(arms::gripper_limits("barrett_hand"), hand_config(0.0));
  hand.move({0.0, 0.1, 20});  // width 0: close_grasp, until the fingers stall
  hand.wait(5);
  const arms::GripperStatus g = hand.status();
  EXPECT_EQ(g.contact, arms::GripperContact::Inner);
  EXPECT_TRUE(g.holding());
  EXPECT_NEAR(g.width, rosnode::wam::width_of_angles(1.2, 1.2), 1e-3);
  const auto calls = services();
  ASSERT_EQ(calls.size(), 1u) << "spread already 0: not commanded";
  EXPECT_EQ(calls[0].at("service"), "close_grasp");

  hand.move({0.2, 0.1, 20});
  hand.wait(5);
  EXPECT_FALSE(hand.status().object_detected());
}

TEST_F(WamTest, HandWithoutWamNodeIsAClearError) {
  BarrettHandConfig h;
  h.connect_timeout_s = 0.5;
  try {
    BarrettHand hand(arms::gripper_limits("barrett_hand"), h);
    ADD_FAILURE() << "connected without a hand";
  } catch (const arms::BackendError& e) {
    EXPECT_NE(std::string(e.what()).find("/bhand/joint_states"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(master_.uri()), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace graspflow::rostest
