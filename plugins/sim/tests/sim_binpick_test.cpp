// The bin-picking cell's placing in the physics: station_pick with the graph's parameters
// (graphs/binpick_ur10e.yaml) on the sim UR10e + RG6, fed with targets from the physics' part
// poses instead of perception (this measures the arm's cycle alone). Each screw goes bin ->
// station -> re-taken there -> its slot, head down; at the end every screw must still stand in its
// slot (placement_outcome's rule: centre within 8 mm of the slot, axis within 20 deg of vertical,
// head down). This is the test of the scene's physics too: with MuJoCo's default pyramidal cone a
// held screw crept 8 mm out of the jaws and turned 12 deg on the way; a round head standing on
// the socket's floor has one contact point, and most screws fell over against the socket's wall.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>

#include <opencv2/imgcodecs.hpp>

#include "sim_cell.hpp"
#include "render.hpp"
#include "station_pick.hpp"

namespace graspflow::arms::test {
namespace {

struct Binpick {
  Cell c{cell_scene("binpick_ur10e.xml"), "ur10e", "ur10e_base"};
  StationPick strategy{config()};
  PickCell cell{*c.arm, *c.hand};

  static StationPickConfig config() {
    StationPickConfig cfg;
    cfg.station_release_height = 0.006;
    cfg.place_grasp_offset = 0.015;
    cfg.place_height = 0.05;
    cfg.held_width_tolerance = 0.004;
    cfg.contact_force = 30;  // guarded descents, as the graph's
    cfg.contact_time = 2;
    cfg.blocked_picks = 1;
    // Two columns: the four screws go into two rows, so the second row's placings pass over the
    // first's standing screws (with place_approach_height 0.08 the held screw knocked one over).
    cfg.cols = 2;
    return cfg;
  }

  // The part's pose as perception reports it: at its centre, x along its axis towards the head,
  // approached from above; stamped now (after the last motion).
  PickTarget truth(const std::string& id, double width) {
    const Eigen::Isometry3d w = c.object_pose(id);
    Eigen::Vector3d x = w.linear().col(0);
    x.z() = 0;
    PickTarget t;
    t.pose = c.in_base(tool_pose(w.translation(), -Eigen::Vector3d::UnitZ(), x));
    t.width = width;
    t.object_id = id;
    t.stamp_ns = c.arm->now_ns();
    return t;
  }

  PickResult step(const std::string& id) {
    const double t0 = c.world->time();
    const PickResult r = strategy.on_target(cell, truth(id, 0.008));
    // The last guarded motion's contact (the lowering, or the descent where that stopped): how hard
    // and how long the arm pressed on something (the figures behind the graph's contact_force and
    // contact_time).
    const arms::ContactWatch& w = c.arm->last_contact();
    std::printf("[%7.2f s] %s: %s (last guarded motion: peak %.1f N, %.3f s above %.0f N)\n", c.world->time(), id.c_str(),
                r.message.c_str(), w.peak, w.longest, w.stop.force);
    if (const char* dir = std::getenv("BINPICK_FRAMES")) pictures(dir, id, t0);
    return r;
  }

  // BINPICK_FRAMES=DIR: the pattern seen from the side every 0.25 s of each call, as DIR/NN_ID_KKK.png
  // (for looking at a placing that fails).
  void pictures(const std::string& dir, const std::string& id, double t0) {
    static int call = 0;
    ++call;
    sim::Renderer renderer(*c.world, 480, 360);
    sim::RenderRequest rq;
    rq.width = 480;
    rq.height = 360;
    rq.fovy_deg = 40;
    rq.depth = false;
    const Eigen::Vector3d eye(0.33, 0.18, 0.95), at(0.33, 0.39, 0.84);
    const Eigen::Vector3d z = (at - eye).normalized(), x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
    rq.world_T_optical.linear() << x, z.cross(x), z;
    rq.world_T_optical.translation() = eye;
    auto d = c.world->make_data();
    sim::RenderOutput out;
    int k = 0;
    for (double t = std::max(t0, c.world->time() - 29); t <= c.world->time(); t += 0.25) {
      if (!c.world->recorded_state_at(std::llround(t * 1e9), d.get())) continue;
      renderer.render(d.get(), rq, out);
      char name[512];
      std::snprintf(name, sizeof name, "%s/%02d_%s_%03d.png", dir.c_str(), call, id.c_str(), k++);
      cv::imwrite(name, out.bgr);
    }
  }

  // Where the screw stands: centre offset from slot k (m) and its head axis from vertical (deg).
  struct Stand {
    double offset, tilt_deg;
    bool head_down;
  };
  Stand stand(const std::string& id, int k) {
    const Eigen::Isometry3d w = c.object_pose(id);
    const Eigen::Vector3d slot = c.world_T_base * strategy.slot_position(k);
    const Eigen::Vector3d axis = w.linear().col(0);
    return {std::hypot(w.translation().x() - slot.x(), w.translation().y() - slot.y()),
            std::acos(std::min(1.0, std::abs(axis.z()))) * 180 / M_PI, axis.z() < 0};
  }
};

// screw_0 and screw_5 lie side by side in the scene's bin: the jaws close on both (about 15 mm),
// and the strategy puts them back (held_width_tolerance) instead of carrying two; screw_5 is
// picked later.
TEST(SimBinpick, ScrewsGoFromTheBinOverTheStationIntoThePatternHeadDown) {
  Binpick b;
  b.c.world->advance(0.5);  // the parts settle
  // The scene starts at the bin shot pose: the first target is picked from there.
  std::vector<std::pair<std::string, int>> placed;  // screw, slot
  int put_back = 0, blocked = 0;
  std::vector<std::string> queue = {"screw_0", "screw_1", "screw_2", "screw_3", "screw_4", "screw_5"};
  for (std::size_t k = 0; k < queue.size(); ++k) {
    const std::string id = queue[k];
    const int slot = b.strategy.next_slot();
    const PickResult first = b.step(id);
    if (first.status != PickResult::Status::Running) {
      put_back += first.message.rfind("not picked: the gripper closed at", 0) == 0;
      // A descent stopped at contact: tried again once, after the others (as the cell does).
      if (first.message.find("stopped at contact") != std::string::npos && ++blocked == 1) queue.push_back(id);
      continue;
    }
    const PickResult second = b.step(id);
    ASSERT_EQ(second.status, PickResult::Status::Done) << second.message;
    if (b.strategy.next_slot() == slot + 1) placed.emplace_back(id, slot);
  }
  EXPECT_EQ(put_back, 1);  // screw_0, with screw_5 beside it
  // screw_3's left jaw comes down on the lighter: the descent stops, twice. (Without the contact
  // stop the jaw pressed on the lighter with up to 94 N for 18 s until it gave way.)
  EXPECT_EQ(blocked, 2);
  b.c.world->advance(1.0);
  // Every screw placed, and each still stands in its slot once the later ones went in beside it
  // and behind it.
  EXPECT_EQ(placed.size(), 4u);
  for (const auto& [screw, k] : placed) {
    const auto s = b.stand(screw, k);
    std::printf("  %s in slot %d: %.1f mm off, %.1f deg from vertical, head %s\n", screw.c_str(), k, s.offset * 1000,
                s.tilt_deg, s.head_down ? "down" : "up");
    EXPECT_LT(s.offset, 0.008) << screw;
    EXPECT_LT(s.tilt_deg, 20) << screw;
    EXPECT_TRUE(s.head_down) << screw;
  }
}

// A guarded descent (the strategy's contact_force) with open jaws onto an empty spot of the bin,
// aimed 15 mm below the floor: the fingers meet the floor, the arm stops there (Blocked, not a
// fault, the jaws above the aimed pose) and takes the next motion. Without the contact stop the
// same descent stalls against the floor and faults the arm.
TEST(SimBinpick, AGuardedDescentStopsOnTheBinFloorAndTheArmTakesCommandsAgain) {
  for (const bool guarded : {true, false}) {
    Binpick b;
    b.c.world->advance(0.5);
    // The spot of the bin (inner 0.36 x 0.26 m round (0.6, -0.25), floor top at world z 0.81)
    // farthest from every part.
    const std::vector<std::string> parts = {"screw_0", "screw_1", "screw_2", "screw_3", "screw_4", "screw_5", "lighter", "marker"};
    Eigen::Vector3d spot = Eigen::Vector3d::Zero();
    double best = -1;
    for (double x = 0.47; x <= 0.73; x += 0.01)
      for (double y = -0.35; y <= -0.15; y += 0.01) {
        double nearest = 1e9;
        for (const auto& id : parts) nearest = std::min(nearest, (b.c.object_pose(id).translation().head<2>() - Eigen::Vector2d(x, y)).norm());
        if (nearest > best) best = nearest, spot = Eigen::Vector3d(x, y, 0.81 - 0.015);
      }
    ASSERT_GT(best, 0.05);
    const Eigen::Isometry3d aim = b.c.in_base(tool_pose(spot, -Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX()));
    Eigen::Isometry3d over = aim;
    over.translation().z() += 0.12;
    ArmBackend& arm = *b.c.arm;
    b.c.grip(0.04, 40);
    const CartesianPath to_over = plan_cartesian(arm.ik(), arm.joint_state().q, over, {});
    ASSERT_TRUE(to_over.complete()) << to_over.error;
    arm.execute(arm.guard().fit(to_over.q, arm.joint_state().q, arm.guard().limits().max_velocity * 0.25,
                                arm.guard().limits().max_acceleration * 0.25, 0.008));
    ASSERT_EQ(arm.wait_motion(10), MotionEnd::Reached);
    const CartesianPath down = plan_cartesian(arm.ik(), arm.joint_state().q, aim, {});
    ASSERT_TRUE(down.complete()) << down.error;
    const JointTrajectory descend = arm.guard().fit(down.q, arm.joint_state().q, arm.guard().limits().max_velocity * 0.25,
                                                    arm.guard().limits().max_acceleration * 0.25, 0.008);
    if (!guarded) {
      arm.execute(descend);
      EXPECT_THROW(arm.wait_motion(0.5), BackendError);
      EXPECT_TRUE(arm.faulted());
      EXPECT_NE(arm.fault().find("bin_floor"), std::string::npos) << arm.fault();
      continue;
    }
    arm.execute(descend, ContactStop{30});  // the graph's contact_force
    ASSERT_EQ(arm.wait_motion(10), MotionEnd::Blocked);
    EXPECT_FALSE(arm.faulted()) << arm.fault();
    const Eigen::Vector3d tcp = b.c.tcp_now();
    std::printf("  stopped at contact with the TCP %.1f mm above the aimed pose (floor at +15 mm), %.1f N now\n",
                (tcp.z() - spot.z()) * 1000, b.c.arm->contact_force());
    EXPECT_GT(tcp.z(), spot.z() + 0.003);
    EXPECT_LT(tcp.z(), spot.z() + 0.12 - 0.06);  // well down before it met the floor
    EXPECT_FALSE(arm.joint_state().moving);
    // It takes the next motion: back up.
    const CartesianPath up = plan_cartesian(arm.ik(), arm.joint_state().q, over, {});
    ASSERT_TRUE(up.complete()) << up.error;
    arm.execute(arm.guard().fit(up.q, arm.joint_state().q, arm.guard().limits().max_velocity * 0.25,
                                arm.guard().limits().max_acceleration * 0.25, 0.008));
    EXPECT_EQ(arm.wait_motion(10), MotionEnd::Reached);
  }
}

// A held screw lowered onto the bin floor (the guarded lowering of station_pick): the contact
// measure is the net force on the arm, as a wrist sensor reads it, so the jaws' grip on the screw
// (each jaw pressing 40 N) does not count while it is carried, and the screw meeting the floor
// does: the arm stops there, above the aimed pose.
TEST(SimBinpick, AHeldPartLoweredOntoTheFloorStopsAtContact) {
  Binpick b;
  b.c.world->advance(0.5);
  ArmBackend& arm = *b.c.arm;
  auto fit = [&](const std::vector<JointVector>& path) {
    return arm.guard().fit(path, arm.joint_state().q, arm.guard().limits().max_velocity * 0.25,
                           arm.guard().limits().max_acceleration * 0.25, 0.008);
  };
  auto line = [&](const Eigen::Isometry3d& goal) {
    const CartesianPath p = plan_cartesian(arm.ik(), arm.joint_state().q, goal, {});
    EXPECT_TRUE(p.complete()) << p.error;
    return fit(p.q);
  };
  // screw_1 lies alone: taken from above, across its axis.
  const Eigen::Isometry3d w = b.c.object_pose("screw_1");
  Eigen::Vector3d x = w.linear().col(0);
  x.z() = 0;
  const Eigen::Isometry3d grasp = b.c.in_base(tool_pose(w.translation(), -Eigen::Vector3d::UnitZ(), x.normalized()));
  Eigen::Isometry3d over = grasp;
  over.translation().z() += 0.12;
  b.c.grip(0.03, 40);
  arm.execute(line(over));
  ASSERT_EQ(arm.wait_motion(10), MotionEnd::Reached);
  arm.execute(line(grasp));
  ASSERT_EQ(arm.wait_motion(10), MotionEnd::Reached);
  b.c.grip(0.0, 40);
  ASSERT_TRUE(b.c.hand->status().holding()) << "the jaws closed on nothing";
  arm.execute(line(over));
  ASSERT_EQ(arm.wait_motion(10), MotionEnd::Reached);
  b.c.world->advance(0.3);
  const double carried = b.c.arm->contact_force();
  std::printf("  carrying the screw: %.2f N on the arm\n", carried);
  EXPECT_LT(carried, 2.0);  // its weight (~0.05 N) and the jaws' settling, not their 40 N grip
  // Lowered to 15 mm under the floor where it was taken (the screw's axis was ~6 mm above it).
  Eigen::Isometry3d below = grasp;
  below.translation().z() -= 0.021;
  arm.execute(line(below), ContactStop{30, 0.02});
  ASSERT_EQ(arm.wait_motion(10), MotionEnd::Blocked);
  EXPECT_FALSE(arm.faulted()) << arm.fault();
  const Eigen::Vector3d tcp = b.c.in_base(Eigen::Isometry3d(Eigen::Translation3d(b.c.tcp_now()))).translation();
  std::printf("  stopped with the TCP %.1f mm above the aimed pose, peak %.1f N\n", (tcp.z() - below.translation().z()) * 1000,
              b.c.arm->last_contact().peak);
  EXPECT_GT(tcp.z(), below.translation().z() + 0.005);
  EXPECT_TRUE(b.c.hand->status().holding());
}

}  // namespace
}  // namespace graspflow::arms::test
