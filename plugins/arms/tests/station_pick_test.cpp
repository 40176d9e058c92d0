// The station_pick strategy ([UR10e-binpick] §6) on the ideal UR10e with the RG6's limits, in the
// binpick_ur10e cell's geometry: the cycle bin -> station -> slot step by step, the slots filled
// in order, the 180° turn exactly when the head lies on the wrong side (and the head down at the
// slot either way), stale, unreachable and too many targets refused with nothing sent, the
// two-shot offset, a stop between motions, and the parameters prepare() refuses.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "arm_params.hpp"
#include "clocked_arm.hpp"
#include "graspflow/testing.hpp"
#include "graspflow/types/grasp_targets.hpp"
#include "station_pick.hpp"
#include "graspflow/math.hpp"

namespace graspflow::arms {
namespace {

// Under the sanitizers (-O0) one cycle plans for ~14 s instead of 0.05 s: the loops over slots,
// yaws and places run a few of their cases there (the same code paths), all of them in Release.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif

// The defaults with trajectories sampled at 25 Hz instead of the UR's 125 Hz: what the tests check
// (steps, poses, straightness, what was sent) does not depend on the sample rate, and the guard
// checks every sample, which at -O0 dominates a run.
StationPickConfig test_config() {
  StationPickConfig c;
  c.period = 0.04;
  return c;
}

constexpr double kScrewWidth = 0.008;  // the cell's M8 screws, across the shaft

// The cell's UR10e + RG6: the TCP 0.225 m from the flange (models/ur10e_rg6); the workspace
// above the table top (base z 0), the bin floor at base z 0.01.
RobotModel ur10e_rg6() {
  RobotModel m = ur10e();
  m.tool.translation().z() = 0.225;
  return m;
}

MotionGuard cell_guard(const RobotModel& m) {
  SafetyLimits l = SafetyLimits::of(m);
  l.workspace.min = Eigen::Vector3d(-0.3, -0.8, 0.005);
  l.workspace.max = Eigen::Vector3d(1.2, 0.9, 1.3);
  l.max_tcp_speed = 0.25;  // arm_params' default
  return MotionGuard(m, l);
}

struct BinpickCell {
  RobotModel model = ur10e_rg6();
  ClockedArm arm;
  IdealGripper hand{gripper_limits("onrobot_rg6")};
  PickCell cell{arm, hand};
  explicit BinpickCell(const JointVector& start = ur10e().poses.at("shot"))
      : arm(cell_guard(model), make_ik_solver(model), start) {
    hand.close_on(kScrewWidth);
  }
  std::int64_t now() { return arm.now_ns().value(); }
  Eigen::Isometry3d tcp() { return model.fk(arm.joint_state().q); }
};

// A screw lying flat with its head towards yaw (about base z): the target's x from tail to head.
PickTarget screw(const Eigen::Vector3d& p, double yaw_deg, std::int64_t stamp) {
  PickTarget t;
  t.pose.linear() = Eigen::AngleAxisd(yaw_deg * kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  t.pose.translation() = p;
  t.width = kScrewWidth;
  t.object_id = "screw";
  t.stamp_ns = stamp;
  return t;
}
const Eigen::Vector3d kInBin(0.55, -0.22, 0.0175), kOnStation(0.603, 0.118, 0.0175);

using Steps = std::vector<std::string>;
const Steps kToStation = {"to_pick",    "open",  "descend", "close", "lift",
                          "to_station", "lower", "release", "rise",  "to_station_shot"};
const Steps kToSlot = {"to_pick", "open",  "descend", "close", "lift",
                       "to_slot", "lower", "release", "rise",  "to_bin_shot"};

bool is_gripper_step(const std::string& s) {
  return s == "open" || s == "close" || s == "release" || s == "drop";
}

// The TCP at the end of each arm motion of a call, by step name (the arm's trajectories since `from`).
std::map<std::string, Eigen::Isometry3d> motion_ends(BinpickCell& c, const PickResult& r, std::size_t from) {
  std::map<std::string, Eigen::Isometry3d> ends;
  std::size_t k = from;
  for (const auto& s : r.steps) {
    if (is_gripper_step(s)) continue;
    EXPECT_LT(k, c.arm.trajectories().size()) << s;
    if (k >= c.arm.trajectories().size()) break;
    ends[s] = c.model.fk(c.arm.trajectories()[k++].q.back());
  }
  EXPECT_EQ(k, c.arm.trajectories().size());
  return ends;
}

const JointTrajectory& trajectory_of(BinpickCell& c, const PickResult& r, std::size_t from, const std::string& step) {
  std::size_t k = from;
  for (const auto& s : r.steps) {
    if (s == step) break;
    if (!is_gripper_step(s)) ++k;
  }
  return c.arm.trajectories().at(k);
}

void expect_near(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double tol, const std::string& what) {
  EXPECT_LT((a - b).norm(), tol) << what << ": " << a.transpose() << " vs " << b.transpose();
}

void expect_straight(const RobotModel& m, const JointTrajectory& t) {
  const Eigen::Vector3d a = m.fk(t.q.front()).translation(), b = m.fk(t.q.back()).translation();
  for (const auto& q : t.q) EXPECT_LT(((m.fk(q).translation() - a).cross(b - a)).norm() / (b - a).norm(), 1e-4);
}

// One full cycle from the bin shot pose; returns the Station call's result, `from` = the index of
// its first trajectory.
PickResult cycle(StationPick& s, BinpickCell& c, double station_yaw_deg, std::size_t* from = nullptr) {
  const PickResult bin = s.on_target(c.cell, screw(kInBin, 30, c.now()));
  EXPECT_EQ(bin.status, PickResult::Status::Running) << bin.message;
  if (from) *from = c.arm.trajectories().size();
  return s.on_target(c.cell, screw(kOnStation, station_yaw_deg, c.now()));
}

TEST(StationPick, RunsBinToStationToSlotOnTheIdealUr10e) {
  BinpickCell c;
  StationPick s{test_config()};
  s.prepare(c.cell);
  const Eigen::Isometry3d shot = c.tcp();
  // [UR10e-binpick] §6 steps 2-4: the part in the bin -> the station -> the station shot.
  const PickResult bin = s.on_target(c.cell, screw(kInBin, 30, c.now()));
  ASSERT_EQ(bin.status, PickResult::Status::Running) << bin.message;
  EXPECT_NE(bin.message.find("waiting for its re-detection"), std::string::npos) << bin.message;
  EXPECT_EQ(bin.steps, kToStation);
  EXPECT_TRUE(bin.holding);
  EXPECT_GT(bin.motion_time, 1.0);
  auto ends = motion_ends(c, bin, 0);
  expect_near(ends["descend"].translation(), kInBin, 1e-6, "bin grasp");
  expect_near(ends["descend"].linear().col(2), -Eigen::Vector3d::UnitZ(), 1e-6, "bin grasp: tool down");
  // The fingers close across the part: the tool x along its axis (30° from base x).
  expect_near(ends["descend"].linear().col(0), Eigen::Vector3d(std::cos(30 * kDeg), std::sin(30 * kDeg), 0), 1e-6,
              "bin grasp: tool x along the part");
  expect_near(ends["lift"].translation(), kInBin + Eigen::Vector3d(0, 0, 0.12), 1e-6, "lift");
  // Released lying along down_side() (base +x with place_yaw 180°), 15 mm above the plate.
  expect_near(ends["lower"].translation(), Eigen::Vector3d(0.6, 0.12, 0.025), 1e-6, "station release");
  expect_near(ends["lower"].linear().col(0), Eigen::Vector3d::UnitX(), 1e-6, "station release: along down_side");
  expect_straight(c.model, trajectory_of(c, bin, 0, "descend"));
  expect_straight(c.model, trajectory_of(c, bin, 0, "lower"));
  EXPECT_LT((c.arm.joint_state().q - s.station_shot_joints()).norm(), 1e-12);
  expect_near(c.tcp().translation(), Eigen::Vector3d(0.6, 0.12, 0.635), 1e-6, "station shot");
  EXPECT_LT(rotation_error(c.tcp(), shot), 1e-6);  // the bin shot's camera orientation
  ASSERT_EQ(c.hand.commands().size(), 3u);
  EXPECT_NEAR(c.hand.commands()[0].width, 0.04, 1e-12);  // open
  EXPECT_NEAR(c.hand.commands()[1].width, 0.0, 1e-12);   // close (stops on the screw)
  EXPECT_NEAR(c.hand.commands()[2].width, 0.04, 1e-12);  // release
  EXPECT_NEAR(c.hand.commands()[1].force, 40, 1e-12);

  // Steps 5-7: the part on the station, head along down_side: no turn; into slot 0, head down.
  const std::size_t from = c.arm.trajectories().size();
  const PickResult st = s.on_target(c.cell, screw(kOnStation, 0, c.now()));
  ASSERT_EQ(st.status, PickResult::Status::Done) << st.message;
  EXPECT_EQ(st.steps, kToSlot);
  EXPECT_TRUE(st.holding);
  EXPECT_NE(st.message.find("slot 0"), std::string::npos) << st.message;
  ends = motion_ends(c, st, from);
  expect_near(ends["descend"].translation(), kOnStation, 1e-6, "station grasp");
  const Eigen::Vector3d slot0(0.305, 0.37, 0.02 + 0.036);
  expect_near(ends["to_slot"].translation(), slot0 + Eigen::Vector3d(0, 0, s.config().place_approach_height), 1e-6, "over slot 0");
  expect_near(ends["lower"].translation(), slot0, 1e-6, "slot 0");
  expect_near(ends["lower"].linear().col(0), -Eigen::Vector3d::UnitZ(), 1e-6, "placed: the part's axis vertical");
  expect_near(ends["lower"].linear().col(2), -Eigen::Vector3d::UnitX(), 1e-6, "placed: the tool along place_yaw");
  expect_straight(c.model, trajectory_of(c, st, from, "lower"));
  EXPECT_LT((c.arm.joint_state().q - s.bin_shot_joints()).norm(), 1e-12);  // back at the bin shot: repeat
  EXPECT_EQ(s.next_slot(), 1);
  EXPECT_EQ(s.phase(), StationPick::Phase::Bin);
}

TEST(StationPick, FillsTheSlotsInOrderAndRefusesAPartForAFullPattern) {
  BinpickCell c;
  StationPickConfig cfg = test_config();
  cfg.first_slot = kSanitized ? 10 : 0;
  StationPick s{cfg};
  s.prepare(c.cell);
  for (int k = cfg.first_slot; k < 12; ++k) {
    std::size_t from = 0;
    const PickResult r = cycle(s, c, 0, &from);
    ASSERT_EQ(r.status, PickResult::Status::Done) << "slot " << k << ": " << r.message;
    const Eigen::Vector3d slot(0.305 + 0.03 * (k % 4), 0.37 + 0.03 * (k / 4), 0.056);
    expect_near(motion_ends(c, r, from)["lower"].translation(), slot, 1e-6, "slot " + std::to_string(k));
  }
  const std::size_t sent = c.arm.trajectories().size(), commands = c.hand.commands().size();
  const PickResult full = s.on_target(c.cell, screw(kInBin, 30, c.now()));
  EXPECT_EQ(full.status, PickResult::Status::Rejected);
  EXPECT_NE(full.message.find("the pattern is full: all 12 slots (3 x 4)"), std::string::npos) << full.message;
  EXPECT_NE(full.message.find("nothing was sent"), std::string::npos) << full.message;
  EXPECT_EQ(c.arm.trajectories().size(), sent);
  EXPECT_EQ(c.hand.commands().size(), commands);
}

// [UR10e-binpick] §6 step 6: the 180° turn only when the head lies on the side the placing tilt
// turns up (base -x with place_yaw 180°); either way the head ends at the bottom of the slot.
TEST(StationPick, TurnsExactlyWhenTheHeadPointsTheWrongWay) {
  std::map<double, double> wrist3_at_grasp;
  const std::vector<double> yaws = kSanitized ? std::vector<double>{0.0, 180.0}
                                               : std::vector<double>{0.0, 45.0, 80.0, -80.0, 100.0, -100.0, 135.0, 180.0};
  for (const double yaw : yaws) {
    BinpickCell c;
    StationPick s{test_config()};
    s.prepare(c.cell);
    std::size_t from = 0;
    const PickResult r = cycle(s, c, yaw, &from);
    ASSERT_EQ(r.status, PickResult::Status::Done) << yaw << ": " << r.message;
    const bool wrong_side = std::cos(yaw * kDeg) < 0;
    const bool turned = std::find(r.steps.begin(), r.steps.end(), "turn_180") != r.steps.end();
    EXPECT_EQ(turned, wrong_side) << "head at " << yaw << " deg";
    if (wrong_side) {
      EXPECT_EQ(r.steps[1], "turn_180");
      EXPECT_NE(r.message.find("turned 180 degrees"), std::string::npos) << r.message;
    }
    auto ends = motion_ends(c, r, from);
    const Eigen::Vector3d head(std::cos(yaw * kDeg), std::sin(yaw * kDeg), 0);
    // The grasp: the tool x (the end the tilt turns down) on the head.
    expect_near(ends["descend"].linear().col(0), head, 1e-6, "grasp x for head at " + std::to_string(yaw));
    // The turn is about the tool axis over the part: same position, x reversed.
    if (turned) {
      expect_near(ends["turn_180"].translation(), ends["to_pick"].translation(), 1e-6, "turn in place");
      expect_near(ends["turn_180"].linear().col(0), -ends["to_pick"].linear().col(0), 1e-6, "turned x");
      expect_near(ends["turn_180"].linear().col(2), ends["to_pick"].linear().col(2), 1e-6, "same tool axis");
    }
    // The head, fixed in the fingers, points straight down at the slot.
    const Eigen::Vector3d head_in_tool = ends["descend"].linear().transpose() * head;
    expect_near(ends["lower"].linear() * head_in_tool, -Eigen::Vector3d::UnitZ(), 1e-6, "head down at the slot");
    const std::size_t descend = from + 1 + (turned ? 1 : 0);
    wrist3_at_grasp[yaw] = c.arm.trajectories().at(descend).q.back()[5];
  }
  // Heads at 0° and 180°: the same part axis, the wrist half a turn apart.
  EXPECT_NEAR(std::abs(wrap_angle(wrist3_at_grasp[180.0] - wrist3_at_grasp[0.0])), M_PI, 1e-6);
}

TEST(StationPick, OneShotPlacesStraightFromTheBinAndTurnsThere) {
  BinpickCell c;
  StationPickConfig cfg = test_config();
  cfg.mode = StationPickConfig::Mode::OneShot;
  StationPick s(cfg);
  s.prepare(c.cell);
  const PickResult r = s.on_target(c.cell, screw(kInBin, 170, c.now()));
  ASSERT_EQ(r.status, PickResult::Status::Done) << r.message;
  EXPECT_EQ(r.steps, (Steps{"to_pick", "turn_180", "open", "descend", "close", "lift", "to_slot", "lower", "release",
                            "rise", "to_bin_shot"}));
  auto ends = motion_ends(c, r, 0);
  expect_near(ends["lower"].translation(), Eigen::Vector3d(0.305, 0.37, 0.056), 1e-6, "slot 0");
  const Eigen::Vector3d head(std::cos(170 * kDeg), std::sin(170 * kDeg), 0);
  expect_near(ends["lower"].linear() * (ends["descend"].linear().transpose() * head), -Eigen::Vector3d::UnitZ(), 1e-6,
              "head down");
  EXPECT_EQ(s.next_slot(), 1);
}

TEST(StationPick, AFrameFromBeforeTheLastMotionMovesNothing) {
  BinpickCell c;
  StationPick s{test_config()};
  s.prepare(c.cell);
  ASSERT_EQ(s.on_target(c.cell, screw(kInBin, 30, c.now())).status, PickResult::Status::Running);
  const std::size_t sent = c.arm.trajectories().size(), commands = c.hand.commands().size();
  // Taken while the arm was still on its way to the station shot pose.
  const PickResult stale = s.on_target(c.cell, screw(kOnStation, 0, c.now() - 1));
  EXPECT_EQ(stale.status, PickResult::Status::Ignored);
  EXPECT_NE(stale.message.find("stale"), std::string::npos) << stale.message;
  EXPECT_NE(stale.message.find("nothing was sent"), std::string::npos) << stale.message;
  EXPECT_EQ(c.arm.trajectories().size(), sent);
  EXPECT_EQ(c.hand.commands().size(), commands);
  EXPECT_EQ(s.phase(), StationPick::Phase::Station);
  EXPECT_EQ(s.on_target(c.cell, screw(kOnStation, 0, c.now())).status, PickResult::Status::Done);
}

TEST(StationPick, UnreachableOrUnfitTargetsMoveNothing) {
  BinpickCell c;
  StationPick s{test_config()};
  s.prepare(c.cell);
  auto expect_rejected = [&](const PickTarget& t, const std::string& why) {
    const PickResult r = s.on_target(c.cell, t);
    EXPECT_EQ(r.status, PickResult::Status::Rejected) << why;
    EXPECT_NE(r.message.find(why), std::string::npos) << r.message;
    EXPECT_NE(r.message.find("nothing was sent"), std::string::npos) << r.message;
  };
  expect_rejected(screw({1.15, 0.8, 0.0175}, 0, c.now()), "not reachable");           // 1.4 m out: beyond the UR10e
  expect_rejected(screw({0.55, -0.22, -0.05}, 0, c.now()), "outside the workspace");  // under the table top
  PickTarget wide = screw(kInBin, 0, c.now());
  wide.width = 0.2;  // more than the RG6's 160 mm
  expect_rejected(wide, "exceeds the gripper's opening");
  expect_rejected(screw({NAN, 0, 0}, 0, c.now()), "not finite");
  PickTarget upright = screw(kInBin, 0, c.now());
  upright.pose.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  expect_rejected(upright, "lies along its approach");
  EXPECT_TRUE(c.arm.trajectories().empty());
  EXPECT_TRUE(c.hand.commands().empty());
  // Mid-cycle, an unreachable station target keeps the cycle where it was.
  ASSERT_EQ(s.on_target(c.cell, screw(kInBin, 30, c.now())).status, PickResult::Status::Running);
  const std::size_t sent = c.arm.trajectories().size();
  expect_rejected(screw({1.15, 0.85, 0.0175}, 0, c.now()), "not reachable");
  EXPECT_EQ(c.arm.trajectories().size(), sent);
  EXPECT_EQ(s.on_target(c.cell, screw(kOnStation, 0, c.now())).status, PickResult::Status::Done);
}

// [UR10e-binpick] §6: a second frame 6 cm along the robot's y axis before the pick.
TEST(StationPick, TwoShotMovesSixCentimetresAlongYBeforeThePick) {
  BinpickCell c;
  StationPickConfig cfg = test_config();
  cfg.two_shot = true;
  StationPick s(cfg);
  s.prepare(c.cell);
  const Eigen::Isometry3d shot = c.tcp();
  const PickResult first = s.on_target(c.cell, screw(kInBin, 30, c.now()));
  ASSERT_EQ(first.status, PickResult::Status::Running) << first.message;
  EXPECT_EQ(first.steps, Steps{"second_shot"});
  expect_near(c.tcp().translation(), shot.translation() + Eigen::Vector3d(0, 0.06, 0), 1e-6, "second shot");
  EXPECT_LT(rotation_error(c.tcp(), shot), 1e-6);
  ASSERT_EQ(c.arm.trajectories().size(), 1u);
  expect_straight(c.model, c.arm.trajectories()[0]);
  EXPECT_TRUE(c.hand.commands().empty());
  EXPECT_EQ(s.phase(), StationPick::Phase::SecondShot);
  // The target from both shots: picked from the second shot pose, on to the station.
  EXPECT_EQ(s.on_target(c.cell, screw(kInBin, 30, c.now() - 1)).status, PickResult::Status::Ignored);  // stale
  const PickResult bin = s.on_target(c.cell, screw(kInBin, 30, c.now()));
  ASSERT_EQ(bin.status, PickResult::Status::Running) << bin.message;
  EXPECT_EQ(bin.steps, kToStation);
  const PickResult st = s.on_target(c.cell, screw(kOnStation, 0, c.now()));
  ASSERT_EQ(st.status, PickResult::Status::Done) << st.message;
  EXPECT_LT((c.arm.joint_state().q - s.bin_shot_joints()).norm(), 1e-12);  // the first shot pose
  EXPECT_EQ(s.phase(), StationPick::Phase::Bin);
}

TEST(StationPick, StopsBetweenMotionsWithTheArmStopped) {
  BinpickCell c;
  int asked = 0;
  c.cell.should_stop = [&] { return ++asked > 3; };  // after to_pick, open, descend
  StationPick s{test_config()};
  s.prepare(c.cell);
  const PickResult r = s.on_target(c.cell, screw(kInBin, 30, c.now()));
  EXPECT_EQ(r.status, PickResult::Status::Stopped) << r.message;
  EXPECT_EQ(r.steps, (Steps{"to_pick", "open", "descend"}));
  EXPECT_EQ(c.arm.trajectories().size(), 2u);
  EXPECT_EQ(c.arm.stops(), 1);
  EXPECT_EQ(c.hand.stops(), 1);
  // Half-way through a cycle: nothing more moves until the graph restarts.
  c.cell.should_stop = [] { return false; };
  const PickResult after = s.on_target(c.cell, screw(kInBin, 30, c.now()));
  EXPECT_EQ(after.status, PickResult::Status::Rejected);
  EXPECT_NE(after.message.find("interrupted"), std::string::npos) << after.message;
  EXPECT_EQ(c.arm.trajectories().size(), 2u);
}

TEST(StationPick, AMissedPartSendsTheArmBackToWhereItWasSeenFrom) {
  BinpickCell c;
  c.hand.close_on(0);  // nothing between the fingers
  StationPick s{test_config()};
  s.prepare(c.cell);
  const PickResult bin = s.on_target(c.cell, screw(kInBin, 30, c.now()));
  ASSERT_EQ(bin.status, PickResult::Status::Done) << bin.message;
  EXPECT_FALSE(bin.holding);
  EXPECT_EQ(bin.steps, (Steps{"to_pick", "open", "descend", "close", "lift", "to_bin_shot"}));
  EXPECT_LT((c.arm.joint_state().q - s.bin_shot_joints()).norm(), 1e-12);
  c.hand.close_on(kScrewWidth);
  ASSERT_EQ(s.on_target(c.cell, screw(kInBin, 30, c.now())).status, PickResult::Status::Running);
  c.hand.close_on(0);
  const PickResult st = s.on_target(c.cell, screw(kOnStation, 0, c.now()));
  ASSERT_EQ(st.status, PickResult::Status::Running) << st.message;
  EXPECT_EQ(st.steps.back(), "to_station_shot");
  EXPECT_EQ(s.phase(), StationPick::Phase::Station);
  EXPECT_EQ(s.next_slot(), 0);
}

// A guarded descent (contact_force) that meets something half-way down: the arm stops there,
// goes straight back up to the pre-grasp pose and to the bin shot; nothing closes. The spot is
// refused for blocked_picks picks, another part is taken meanwhile, and after them the spot is
// tried again.
TEST(StationPick, ADescentStoppedAtContactBacksOffAndTheSpotWaits) {
  BinpickCell c;
  StationPickConfig cfg = test_config();
  cfg.contact_force = 15;
  cfg.blocked_picks = 2;
  cfg.mode = StationPickConfig::Mode::OneShot;
  StationPick s{cfg};
  s.prepare(c.cell);
  c.arm.block_guarded_motions(0.5);
  const std::size_t commands = c.hand.commands().size();
  const PickResult r = s.on_target(c.cell, screw(kInBin, 30, c.now()));
  ASSERT_EQ(r.status, PickResult::Status::Done) << r.message;
  EXPECT_FALSE(r.holding);
  EXPECT_EQ(r.steps, (Steps{"to_pick", "open", "descend (stopped at contact)", "back_off", "to_bin_shot"}));
  EXPECT_NE(r.message.find("stopped at contact"), std::string::npos) << r.message;
  EXPECT_EQ(c.arm.guarded_motions(), 1);
  EXPECT_EQ(c.hand.commands().size(), commands + 1);  // the open; no close
  EXPECT_LT((c.arm.joint_state().q - s.bin_shot_joints()).norm(), 1e-12);
  // The back-off starts where the descent stopped (half-way down) and ends at the pre-grasp pose
  // straight above the target.
  const JointTrajectory& descend = trajectory_of(c, r, 0, "descend (stopped at contact)");
  const JointTrajectory& back = trajectory_of(c, r, 0, "back_off");
  const Eigen::Vector3d stopped_at = c.model.fk(back.q.front()).translation();
  const Eigen::Vector3d top = c.model.fk(descend.q.front()).translation(), bottom = c.model.fk(descend.q.back()).translation();
  EXPECT_GT(stopped_at.z(), bottom.z() + 0.03);
  EXPECT_LT(stopped_at.z(), top.z() - 0.03);
  expect_near(c.model.fk(back.q.back()).translation(), top, 1e-4, "back at the pre-grasp pose");
  expect_straight(c.model, back);
  EXPECT_EQ(s.blocked_spots().size(), 1u);

  // The same spot (within blocked_radius) is refused, nothing moves; another part is picked.
  const std::size_t sent = c.arm.trajectories().size();
  const PickResult again = s.on_target(c.cell, screw(kInBin + Eigen::Vector3d(0.01, 0.005, 0), 80, c.now()));
  EXPECT_EQ(again.status, PickResult::Status::Rejected);
  EXPECT_NE(again.message.find("stopped at contact; not tried again for 2 more pick(s)"), std::string::npos) << again.message;
  EXPECT_EQ(c.arm.trajectories().size(), sent);
  const Eigen::Vector3d other = kInBin + Eigen::Vector3d(-0.06, 0.04, 0);
  EXPECT_EQ(s.on_target(c.cell, screw(other, 30, c.now())).status, PickResult::Status::Done);
  EXPECT_EQ(s.on_target(c.cell, screw(kInBin, 30, c.now())).status, PickResult::Status::Rejected);
  EXPECT_EQ(s.on_target(c.cell, screw(other, 30, c.now())).status, PickResult::Status::Done);
  // Two picks later: tried again (and this time not blocked).
  EXPECT_TRUE(s.blocked_spots().empty());
  const PickResult later = s.on_target(c.cell, screw(kInBin, 30, c.now()));
  ASSERT_EQ(later.status, PickResult::Status::Done) << later.message;
  EXPECT_TRUE(later.holding);
  EXPECT_EQ(c.arm.guarded_motions(), 4 + 3);  // the four descents, and the lowerings of the three parts placed
  // Without picks the spot is refused for blocked_time s of the arm's clock at most (when every
  // part left is refused, no pick comes).
  c.arm.block_guarded_motions(0.5);
  ASSERT_NE(s.on_target(c.cell, screw(kInBin, 30, c.now())).message.find("stopped at contact"), std::string::npos);
  EXPECT_EQ(s.on_target(c.cell, screw(kInBin, 30, c.now())).status, PickResult::Status::Rejected);
  c.arm.now_ += static_cast<std::int64_t>((cfg.blocked_time + 0.1) * 1e9);
  EXPECT_TRUE(s.blocked_spots(c.now()).empty());
  EXPECT_EQ(s.on_target(c.cell, screw(kInBin, 30, c.now())).status, PickResult::Status::Done);

  // An arm that cannot stop at contact is refused at prepare, naming the parameter.
  struct Blind : ClockedArm {
    using ClockedArm::ClockedArm;
    bool can_stop_at_contact() const override { return false; }
  };
  Blind blind(cell_guard(c.model), make_ik_solver(c.model), ur10e().poses.at("shot"));
  PickCell blind_cell{blind, c.hand};
  StationPick t{cfg};
  try {
    t.prepare(blind_cell);
    ADD_FAILURE() << "contact_force was accepted on an arm that cannot stop at contact";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'contact_force' is set, but the ideal arm cannot stop"), std::string::npos)
        << e.what();
  }
}

// The lowering is guarded too: a part stopped above the station (something already lying there)
// is let go where the arm stopped, and the rise starts there, straight up to the pose over the
// station; on the slot the same, and the message says how high it was let go.
TEST(StationPick, ALoweringStoppedAtContactLetsGoThereAndRisesFromThere) {
  BinpickCell c;
  StationPickConfig cfg = test_config();
  cfg.contact_force = 30;
  StationPick s{cfg};
  s.prepare(c.cell);
  c.arm.block_guarded_motions(0.5, 1, /*skip: the descent onto the part*/ 1);
  const PickResult r = s.on_target(c.cell, screw(kInBin, 30, c.now()));
  ASSERT_EQ(r.status, PickResult::Status::Running) << r.message;
  EXPECT_EQ(r.steps, (Steps{"to_pick", "open", "descend", "close", "lift", "to_station", "lower (stopped at contact)",
                            "release", "rise", "to_station_shot"}));
  EXPECT_NE(r.message.find("the lowering stopped at contact"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("let go there"), std::string::npos) << r.message;
  EXPECT_EQ(s.phase(), StationPick::Phase::Station);
  EXPECT_LT((c.arm.joint_state().q - s.station_shot_joints()).norm(), 1e-12);
  const JointTrajectory& lower = trajectory_of(c, r, 0, "lower (stopped at contact)");
  const JointTrajectory& rise = trajectory_of(c, r, 0, "rise");
  const Eigen::Vector3d top = c.model.fk(lower.q.front()).translation(), bottom = c.model.fk(lower.q.back()).translation();
  const Eigen::Vector3d from = c.model.fk(rise.q.front()).translation();
  EXPECT_GT(from.z(), bottom.z() + 0.02) << "the rise starts where the lowering stopped, above the place";
  EXPECT_LT(from.z(), top.z() - 0.02);
  expect_near(c.model.fk(rise.q.back()).translation(), top, 1e-4, "up to the pose over the station");
  expect_straight(c.model, rise);
  // The release came before the rise, at the height the arm stopped.
  const auto& cmds = c.hand.commands();
  ASSERT_FALSE(cmds.empty());
  EXPECT_GT(cmds.back().width, kScrewWidth);

  // On to the slot: its lowering stopped too; placed there, with how high in the message.
  c.arm.block_guarded_motions(0.5, 1, 1);
  const PickResult slot = s.on_target(c.cell, screw(kOnStation, 0, c.now()));
  ASSERT_EQ(slot.status, PickResult::Status::Done) << slot.message;
  EXPECT_NE(slot.message.find("placed in slot 0"), std::string::npos) << slot.message;
  EXPECT_NE(slot.message.find("mm above the place"), std::string::npos) << slot.message;
  EXPECT_EQ(slot.steps.back(), "to_bin_shot");
  EXPECT_LT((c.arm.joint_state().q - s.bin_shot_joints()).norm(), 1e-12);
}

// On the station (one part on a flat plate) a stopped descent is tried again by the next frame;
// the second stop there ends the cycle: Stopped, and every later target is refused.
TEST(StationPick, TwoStoppedDescentsOnTheStationEndTheCycle) {
  BinpickCell c;
  StationPickConfig cfg = test_config();
  cfg.contact_force = 30;
  StationPick s{cfg};
  s.prepare(c.cell);
  ASSERT_EQ(s.on_target(c.cell, screw(kInBin, 30, c.now())).status, PickResult::Status::Running);
  c.arm.block_guarded_motions(0.5, 2);
  const PickResult first = s.on_target(c.cell, screw(kOnStation, 0, c.now()));
  ASSERT_EQ(first.status, PickResult::Status::Running) << first.message;
  EXPECT_EQ(first.steps, (Steps{"to_pick", "open", "descend (stopped at contact)", "back_off", "to_station_shot"}));
  EXPECT_NE(first.message.find("the next frame tries again"), std::string::npos) << first.message;
  EXPECT_EQ(s.phase(), StationPick::Phase::Station);
  EXPECT_LT((c.arm.joint_state().q - s.station_shot_joints()).norm(), 1e-12);
  EXPECT_TRUE(s.blocked_spots().empty());  // the station's spot is not refused: it holds the one part
  const PickResult second = s.on_target(c.cell, screw(kOnStation, 0, c.now()));
  ASSERT_EQ(second.status, PickResult::Status::Stopped) << second.message;
  EXPECT_NE(second.message.find("the second stop on the station"), std::string::npos) << second.message;
  EXPECT_EQ(s.phase(), StationPick::Phase::Interrupted);
  EXPECT_EQ(s.on_target(c.cell, screw(kOnStation, 0, c.now())).status, PickResult::Status::Rejected);

  // Clearing the station (station_timeout) descends guarded too: a stop backs off to the station
  // shot, and the timeout runs again from there.
  BinpickCell d;
  cfg.station_timeout = 5;
  StationPick t{cfg};
  t.prepare(d.cell);
  ASSERT_EQ(t.on_target(d.cell, screw(kInBin, 30, d.now())).status, PickResult::Status::Running);
  d.arm.block_guarded_motions(0.5, 1);
  const PickResult clear = t.on_idle(d.cell, d.now() + 5'000'000'000);
  ASSERT_EQ(clear.status, PickResult::Status::Running) << clear.message;
  EXPECT_EQ(clear.steps, (Steps{"to_station", "open", "descend (stopped at contact)", "back_off", "to_station_shot"}));
  EXPECT_LT((d.arm.joint_state().q - t.station_shot_joints()).norm(), 1e-12);
  EXPECT_EQ(t.on_idle(d.cell, d.now() + 4'000'000'000).status, PickResult::Status::Ignored);
  EXPECT_EQ(t.on_idle(d.cell, d.now() + 5'000'000'000).status, PickResult::Status::Done);  // not blocked this time
}

// Two screws side by side: the jaws stop at twice the width. With held_width_tolerance the pair is
// dropped back into the bin from 0.15 m (base z) and the next frame decides again; without it, the
// pair goes to the station.
TEST(StationPick, ClosingWiderThanThePartDropsItBackIntoTheBin) {
  BinpickCell c;
  c.hand.close_on(2 * kScrewWidth);
  StationPickConfig cfg = test_config();
  cfg.held_width_tolerance = 0.004;
  StationPick s{cfg};
  s.prepare(c.cell);
  const PickResult bin = s.on_target(c.cell, screw(kInBin, 30, c.now()));
  ASSERT_EQ(bin.status, PickResult::Status::Done) << bin.message;
  EXPECT_FALSE(bin.holding);
  EXPECT_EQ(bin.steps, (Steps{"to_pick", "open", "descend", "close", "lift", "to_bin", "drop", "to_bin_shot"}));
  EXPECT_NE(bin.message.find("closed at 16 mm, the part is 8 mm wide"), std::string::npos) << bin.message;
  EXPECT_EQ(s.phase(), StationPick::Phase::Bin);
  EXPECT_LT((c.arm.joint_state().q - s.bin_shot_joints()).norm(), 1e-12);
  const auto ends = motion_ends(c, bin, 0);
  const Eigen::Vector3d shot = c.model.fk(s.bin_shot_joints()).translation();
  expect_near(ends.at("to_bin").translation(), Eigen::Vector3d(shot.x(), shot.y(), 0.15), 1e-6, "drop over the bin");
  ASSERT_GE(c.hand.commands().size(), 2u);
  EXPECT_GT(c.hand.commands().back().width, 0.03);  // the drop opens
  // Within the tolerance (a screw 3 mm wider than the target says): picked as before.
  c.hand.close_on(kScrewWidth + 0.003);
  EXPECT_EQ(s.on_target(c.cell, screw(kInBin, 30, c.now())).status, PickResult::Status::Running);
  // Off (the default): the pair is carried.
  BinpickCell d;
  d.hand.close_on(2 * kScrewWidth);
  StationPick off{test_config()};
  off.prepare(d.cell);
  EXPECT_EQ(off.on_target(d.cell, screw(kInBin, 30, d.now())).status, PickResult::Status::Running);
}

// Nothing seen on the station: frames without a target (on_idle) wait until station_timeout after
// the part was set down, then the part is taken where it was released and dropped over the bin.
TEST(StationPick, NoTargetOnTheStationForTheTimeoutClearsItIntoTheBin) {
  BinpickCell c;
  StationPickConfig cfg = test_config();
  cfg.station_timeout = 5;
  StationPick s{cfg};
  s.prepare(c.cell);
  EXPECT_EQ(s.on_idle(c.cell, c.now()).status, PickResult::Status::Ignored);  // at the bin: nothing to wait for
  ASSERT_EQ(s.on_target(c.cell, screw(kInBin, 30, c.now())).status, PickResult::Status::Running);
  const std::int64_t set_down = c.now();
  const std::size_t sent = c.arm.trajectories().size();
  EXPECT_EQ(s.on_idle(c.cell, set_down + 4'900'000'000).status, PickResult::Status::Ignored);
  EXPECT_EQ(s.on_idle(c.cell, std::nullopt).status, PickResult::Status::Ignored);
  EXPECT_EQ(c.arm.trajectories().size(), sent);
  const PickResult r = s.on_idle(c.cell, set_down + 5'000'000'000);
  ASSERT_EQ(r.status, PickResult::Status::Done) << r.message;
  EXPECT_EQ(r.steps, (Steps{"to_station", "open", "descend", "close", "lift", "to_bin", "drop", "to_bin_shot"}));
  EXPECT_NE(r.message.find("dropped back into the bin"), std::string::npos) << r.message;
  const auto ends = motion_ends(c, r, sent);
  // Taken where it was released (the station's release pose), dropped 0.15 m (base z) over the
  // bin shot's spot, the arm back at the bin shot pose in the Bin phase, the slot still free.
  expect_near(ends.at("descend").translation(), cfg.station_place + Eigen::Vector3d(0, 0, cfg.station_release_height),
              1e-6, "blind pick on the station");
  const Eigen::Vector3d shot = c.model.fk(s.bin_shot_joints()).translation();
  expect_near(ends.at("to_bin").translation(), Eigen::Vector3d(shot.x(), shot.y(), 0.15), 1e-6, "drop over the bin");
  EXPECT_LT((c.arm.joint_state().q - s.bin_shot_joints()).norm(), 1e-12);
  EXPECT_EQ(s.phase(), StationPick::Phase::Bin);
  EXPECT_EQ(s.next_slot(), 0);
  // Off (0, the default): never given up.
  BinpickCell d;
  StationPick wait{test_config()};
  wait.prepare(d.cell);
  ASSERT_EQ(wait.on_target(d.cell, screw(kInBin, 30, d.now())).status, PickResult::Status::Running);
  EXPECT_EQ(wait.on_idle(d.cell, d.now() + 3'600'000'000'000).status, PickResult::Status::Ignored);
}

// The lighter (flat_labels) goes from the station to the tray's lanes in order, lying with its head
// towards +x whichever way it pointed on the station, released at the height it was held at;
// a full tray refuses the next one; screws still go to the pattern.
TEST(StationPick, FlatPartsAreLaidInTheTrayHeadTowardsItsHeadSide) {
  BinpickCell c;
  StationPickConfig cfg = test_config();
  cfg.flat_labels = {"lighter"};
  cfg.tray_lanes = 2;
  StationPick s{cfg};
  s.prepare(c.cell);
  EXPECT_TRUE(s.is_flat("lighter_0"));
  EXPECT_TRUE(s.is_flat("lighter"));
  EXPECT_FALSE(s.is_flat("lighter_x"));
  EXPECT_FALSE(s.is_flat("screw_0"));
  for (const double head_yaw : {170.0, -20.0}) {
    PickTarget bin = screw(kInBin, 30, c.now());
    bin.object_id = "lighter_0";
    ASSERT_EQ(s.on_target(c.cell, bin).status, PickResult::Status::Running);
    const int lane = s.next_lane();
    PickTarget on = screw(kOnStation, head_yaw, c.now());
    on.object_id = "lighter_1";
    const std::size_t sent = c.arm.trajectories().size();
    const PickResult r = s.on_target(c.cell, on);
    ASSERT_EQ(r.status, PickResult::Status::Done) << r.message;
    EXPECT_EQ(r.steps, (Steps{"to_pick", "open", "descend", "close", "lift", "to_tray", "lower", "release", "rise",
                              "to_bin_shot"}));
    EXPECT_NE(r.message.find("laid down in lane " + std::to_string(lane)), std::string::npos) << r.message;
    const auto ends = motion_ends(c, r, sent);
    const Eigen::Isometry3d put = ends.at("lower");
    expect_near(put.translation(),
                s.lane_position(lane) + Eigen::Vector3d(0, 0, kOnStation.z() - cfg.station_place.z() + 0.001), 1e-6,
                "release in the lane");
    EXPECT_GT(put.linear().col(0).x(), 0.9999) << "head " << head_yaw;  // the part's head (the tool x) along +x
    EXPECT_LT(put.linear().col(2).z(), -0.9999);
    EXPECT_EQ(s.next_lane(), lane + 1);
    EXPECT_EQ(s.next_slot(), 0);
  }
  PickTarget bin = screw(kInBin, 30, c.now());
  bin.object_id = "lighter_2";
  ASSERT_EQ(s.on_target(c.cell, bin).status, PickResult::Status::Running);
  PickTarget on = screw(kOnStation, 0, c.now());
  on.object_id = "lighter_2";
  const std::size_t sent = c.arm.trajectories().size();
  const PickResult full = s.on_target(c.cell, on);
  EXPECT_EQ(full.status, PickResult::Status::Rejected);
  EXPECT_NE(full.message.find("the tray is full"), std::string::npos) << full.message;
  EXPECT_EQ(c.arm.trajectories().size(), sent);
  // The lighter stays on the station: a re-detection of it as a screw is not taken.
  const PickResult other = s.on_target(c.cell, screw(kOnStation, 0, c.now()));
  EXPECT_EQ(other.status, PickResult::Status::Ignored);
  EXPECT_NE(other.message.find("where a 'lighter' was set down"), std::string::npos) << other.message;
  EXPECT_EQ(c.arm.trajectories().size(), sent);
  EXPECT_EQ(s.next_slot(), 0);
}

// The part on the station keeps the class it was picked from the bin as: a re-detection of another
// class (the detector took a screw on the station for the pen) moves nothing and the next frame
// decides; a screw seen as a screw goes to the pattern, not to the tray. Frames of another class
// only still run out the station timeout.
TEST(StationPick, ARedetectionOfAnotherClassIsNotThePartSetDown) {
  BinpickCell c;
  StationPickConfig cfg = test_config();
  cfg.flat_labels = {"marker"};
  cfg.station_timeout = 5;
  StationPick s{cfg};
  s.prepare(c.cell);
  PickTarget bin = screw(kInBin, 30, c.now());
  bin.object_id = "screw_2";
  ASSERT_EQ(s.on_target(c.cell, bin).status, PickResult::Status::Running);
  const std::int64_t set_down = c.now();
  const std::size_t sent = c.arm.trajectories().size();
  PickTarget seen_as_pen = screw(kOnStation, 0, set_down);
  seen_as_pen.object_id = "marker_0";
  EXPECT_EQ(s.on_target(c.cell, seen_as_pen).status, PickResult::Status::Ignored);
  EXPECT_EQ(c.arm.trajectories().size(), sent);
  PickTarget seen_as_screw = screw(kOnStation, 0, set_down);
  seen_as_screw.object_id = "screw_0";
  const PickResult placed = s.on_target(c.cell, seen_as_screw);
  ASSERT_EQ(placed.status, PickResult::Status::Done) << placed.message;
  EXPECT_NE(placed.message.find("placed in slot 0"), std::string::npos) << placed.message;
  EXPECT_EQ(s.next_lane(), 0);
  // Only pens seen for 5 s: given up as with no target at all.
  bin.stamp_ns = c.now();
  ASSERT_EQ(s.on_target(c.cell, bin).status, PickResult::Status::Running);
  const std::int64_t again = c.now();
  seen_as_pen.stamp_ns = again + 4'900'000'000;
  EXPECT_EQ(s.on_target(c.cell, seen_as_pen).status, PickResult::Status::Ignored);
  seen_as_pen.stamp_ns = again + 5'000'000'000;
  const PickResult cleared = s.on_target(c.cell, seen_as_pen);
  ASSERT_EQ(cleared.status, PickResult::Status::Done) << cleared.message;
  EXPECT_NE(cleared.message.find("dropped back into the bin"), std::string::npos) << cleared.message;
  EXPECT_EQ(s.next_slot(), 1);
}

// From elsewhere, the first target only brings the arm to the bin shot pose (its frame was not
// taken there).
TEST(StationPick, StartsByGoingToTheBinShotPose) {
  BinpickCell c((JointVector(6) << -0.3, -1.6, 1.3, -1.2, -1.5708, -2.0).finished());
  StationPick s{test_config()};
  s.prepare(c.cell);
  const PickResult r = s.on_target(c.cell, screw(kInBin, 30, c.now()));
  ASSERT_EQ(r.status, PickResult::Status::Running) << r.message;
  EXPECT_EQ(r.steps, (Steps{"to_bin_shot", "open"}));
  expect_near(c.tcp().translation(), Eigen::Vector3d(0.6, -0.25, 0.635), 1e-6, "bin shot TCP");
  EXPECT_EQ(s.on_target(c.cell, screw(kInBin, 30, c.now() - 1)).status, PickResult::Status::Ignored);
  EXPECT_EQ(s.on_target(c.cell, screw(kInBin, 30, c.now())).status, PickResult::Status::Running);
}

void expect_prepare_error(StationPickConfig cfg, const std::string& what, PickCell& cell) {
  try {
    StationPick(cfg).prepare(cell);
    ADD_FAILURE() << "prepare() accepted it; expected an error naming " << what;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

TEST(StationPick, PrepareNamesTheParameterThatDoesNotFit) {
  BinpickCell c;
  StationPickConfig cfg = test_config();
  cfg.bin_shot = JointVector::Zero(5);
  expect_prepare_error(cfg, "'bin_shot' has 5 joints", c.cell);
  cfg.bin_shot = (JointVector(6) << 0, -1.6, 3.5, 0, 0, 0).finished();  // elbow past 180°
  expect_prepare_error(cfg, "'bin_shot'", c.cell);
  cfg = {};
  cfg.bin_shot_tcp = {2.0, 0, 0.5, 0};
  expect_prepare_error(cfg, "'bin_shot_tcp'", c.cell);
  cfg = {};
  cfg.station_shot_tcp = {2.0, 0.12, 0.6, 0};
  expect_prepare_error(cfg, "'station_shot_tcp' at (2, 0.12, 0.6) is not reachable", c.cell);
  cfg = {};
  cfg.station_shot_tcp = {};
  expect_prepare_error(cfg, "give 'station_shot'", c.cell);
  cfg = {};
  cfg.station_place = Eigen::Vector3d(1.5, 0.12, 0.01);
  expect_prepare_error(cfg, "'station_place'", c.cell);
  cfg = {};
  cfg.pattern_origin = Eigen::Vector3d(1.3, 0.4, 0.02);
  expect_prepare_error(cfg, "'pattern_origin'", c.cell);
  cfg = {};
  cfg.pattern_origin = Eigen::Vector3d(0.305, 0.37, -0.05);  // the slots under the workspace floor
  expect_prepare_error(cfg, "slot 0 (row 0, col 0)", c.cell);
  cfg = {};
  cfg.first_slot = 12;
  expect_prepare_error(cfg, "'first_slot' 12", c.cell);
  cfg = {};
  cfg.open_width = 0.2;  // the RG6 opens 160 mm
  expect_prepare_error(cfg, "'open_width' 0.2 m is outside the ideal gripper's range [0, 0.16]", c.cell);
  cfg = {};
  cfg.gripper_force = 150;  // the RG6: 25-120 N
  expect_prepare_error(cfg, "'gripper_force' 150 N", c.cell);
  // A model without the cell's shot pose needs one given.
  RobotModel ur5m = ur5();
  IdealArm ur5_arm(MotionGuard(ur5m, SafetyLimits::of(ur5m)), make_ik_solver(ur5m), ur5m.poses.at("home"));
  PickCell ur5_cell{ur5_arm, c.hand};
  expect_prepare_error(StationPickConfig{}, "no 'shot' pose; give 'bin_shot'", ur5_cell);
  // And the defaults fit the cell: every free slot and the station reachable.
  StationPick ok{test_config()};
  EXPECT_NO_THROW(ok.prepare(c.cell));
  EXPECT_EQ(ok.slot_count(), 12);
}

// The defaults cover the cell: parts anywhere in the bin (2 cm off its walls) and on the station
// plate, at any yaw, go through the whole cycle.
TEST(StationPick, PartsAnywhereInTheBinAndOnTheStationArePlaced) {
  int cycles = 0;
  const int n = kSanitized ? 1 : 3;
  const std::vector<double> yaws = kSanitized ? std::vector<double>{-150.0, 30.0}
                                               : std::vector<double>{-150.0, -90.0, -30.0, 30.0, 90.0, 150.0};
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (const double yaw : yaws) {
        BinpickCell c;
        StationPick s{test_config()};
        s.prepare(c.cell);
        const Eigen::Vector3d in_bin(0.45 + 0.15 * i, -0.36 + 0.11 * j, 0.0175);
        const PickResult bin = s.on_target(c.cell, screw(in_bin, yaw, c.now()));
        ASSERT_EQ(bin.status, PickResult::Status::Running)
            << in_bin.transpose() << " at " << yaw << ": " << bin.message;
        const Eigen::Vector3d on_station(0.55 + 0.05 * i, 0.07 + 0.05 * j, 0.0175);
        const PickResult st = s.on_target(c.cell, screw(on_station, yaw + 45, c.now()));
        ASSERT_EQ(st.status, PickResult::Status::Done)
            << on_station.transpose() << " at " << yaw + 45 << ": " << st.message;
        ++cycles;
      }
  // one_shot: straight from the bin to the pattern, the head judged there.
  StationPickConfig one_shot = test_config();
  one_shot.mode = StationPickConfig::Mode::OneShot;
  for (int i = 0; i < n; ++i)
    for (const double yaw : yaws) {
      BinpickCell c;
      StationPick s(one_shot);
      s.prepare(c.cell);
      const Eigen::Vector3d in_bin(0.45 + 0.15 * i, -0.36 + 0.11 * i, 0.0175);
      const PickResult r = s.on_target(c.cell, screw(in_bin, yaw, c.now()));
      ASSERT_EQ(r.status, PickResult::Status::Done) << in_bin.transpose() << " at " << yaw << ": " << r.message;
      ++cycles;
    }
  EXPECT_EQ(cycles, static_cast<int>(n * n * yaws.size() + n * yaws.size()));
}
// The resource through arm_pick_sink: registered as station_pick, its parameters read and checked.
GraspTargets screw_targets(const Eigen::Vector3d& p, double yaw_deg) {
  GraspTarget t;
  t.object_id = "screw";
  t.pose = screw(p, yaw_deg, 0).pose;
  t.width = kScrewWidth;
  GraspTargets ts;
  ts.targets.push_back(t);
  ts.frame_id = "base_link";
  return ts;
}

const std::string kCell =
    "{ur10e: {type: ideal_arm, params: {model: ur10e, tcp_offset: 0.225, workspace_min: [-0.3, -0.8, 0.005], "
    "workspace_max: [1.2, 0.9, 1.3], initial: [-0.666027767, -1.627446422, 1.299431852, -1.242781757, -1.570796327, "
    "-2.236824094]}}, gripper: {type: ideal_gripper, params: {model: onrobot_rg6, object_width: 0.008}}, ";

TEST(StationPick, RunsAsTheSinksStrategyResource) {
  testing::NodeRunner runner("arm_pick_sink", {GRASPFLOW_PLUGIN_DIR});
  runner.resources(kCell + "pick: {type: station_pick, params: {mode: station}}}")
      .params("{arm: ur10e, gripper: gripper, strategy: pick, max_age: 0}");
  runner.push<GraspTargets>("target", screw_targets(kInBin, 30), 1'000'000'000);
  runner.push<GraspTargets>("target", screw_targets(kOnStation, 180), 2'000'000'000);
  const RunResult r = runner.run();
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(r.report.metrics.count("grasp_attempts"), 1u);
  EXPECT_EQ(r.report.metrics.at("grasp_attempts").count, 1);
  EXPECT_EQ(r.report.metrics.at("grasp_holding").mean, 1.0);
  EXPECT_EQ(r.report.metrics.count("arm_rejected"), 0u);
  ASSERT_EQ(runner.outputs("state").size(), 2u);
  const ArmState& end = runner.outputs("state")[1].get<ArmState>();
  const JointVector shot = ur10e().poses.at("shot");
  for (int j = 0; j < 6; ++j) EXPECT_NEAR(end.q[j], shot[j], 1e-9);

  // A malformed parameter stops the graph at load, naming it.
  testing::NodeRunner bad("arm_pick_sink", {GRASPFLOW_PLUGIN_DIR});
  bad.resources(kCell + "pick: {type: station_pick, params: {station_place: [0.6, 0.12]}}}")
      .params("{arm: ur10e, gripper: gripper, strategy: pick}");
  bad.push<GraspTargets>("target", screw_targets(kInBin, 30), 1'000'000'000);
  try {
    bad.run();
    ADD_FAILURE() << "a 2-value station_place was accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("parameter 'station_place' needs 3 elements"), std::string::npos) << e.what();
  }

  // An unreachable pattern fails the sink's start, before anything moves.
  testing::NodeRunner far("arm_pick_sink", {GRASPFLOW_PLUGIN_DIR});
  far.resources(kCell + "pick: {type: station_pick, params: {pattern_origin: [1.4, 0.4, 0.02]}}}")
      .params("{arm: ur10e, gripper: gripper, strategy: pick}");
  far.push<GraspTargets>("target", screw_targets(kInBin, 30), 1'000'000'000);
  const RunResult f = far.run();
  EXPECT_FALSE(f.ok);
  EXPECT_NE(f.error.find("failed to start: station_pick: slot 0"), std::string::npos) << f.error;
}

}  // namespace
}  // namespace graspflow::arms
