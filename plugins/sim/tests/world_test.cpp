// World: one clock, states of past timestamps from the history,
// scripted mocap motion, seeded randomisation; sensor mounts (body, rig).
#include <gtest/gtest.h>

#include "graspflow/types/ground_truth.hpp"
#include "sim_test_util.hpp"
#include "world.hpp"

namespace gs = graspflow::sim;
using sim_test::scene;

TEST(SimWorld, ASceneThatDoesNotLoadIsAnError) { EXPECT_THROW(gs::World("no/such/scene.xml"), gs::SimError); }

// Controllers run before every physics step, whoever steps: a sensor asking for a later time or
// advance_until. Here one drives a cube up at 0.1 m/s (mocap-free: a force on its free joint).
TEST(SimWorld, ControllersRunOnEveryStepWhoeverSteps) {
  gs::World world(scene("ur5_kinect.xml"));
  const int cube = world.body_id("obj_pink_cube");
  int steps = 0;
  const int id = world.add_controller([&](const mjModel* m, mjData* d, double t) {
    EXPECT_NEAR(t, d->time, 1e-9);
    ++steps;
    // cancel gravity on the cube (0.1 kg) and push it up a little
    d->xfrc_applied[6 * cube + 2] = 0.1 * -m->opt.gravity[2] + 0.05;
  });
  auto d = world.make_data();
  world.state_at(500'000'000, d.get());  // a sensor steps 0.5 s
  EXPECT_EQ(steps, 250);
  EXPECT_TRUE(world.advance_until([&](const mjModel*, const mjData* data) { return data->xpos[3 * cube + 2] > 0.30; }, 5));
  EXPECT_NEAR(world.time(), double(steps) * world.timestep(), 1e-9);
  world.remove_controller(id);
  const int before = steps;
  world.advance(0.1);
  EXPECT_EQ(steps, before);
  EXPECT_FALSE(world.advance_until([](const mjModel*, const mjData*) { return false; }, 0.01));
}

TEST(SimWorld, PastTimestampsSeeTheirOwnStateAndTheHandFollowsItsWaypoints) {
  gs::World world(scene("handover.xml"));
  const int box = world.body_id("obj_box");
  auto d = world.make_data();
  world.state_at(0, d.get());
  const Eigen::Vector3d start = world.body_pose(d.get(), box).translation();
  world.state_at(5'000'000'000, d.get());  // waypoint 2 at t = 5 s: hand at (0.60, -0.03, 1.02)
  const Eigen::Vector3d at5 = world.body_pose(d.get(), box).translation();
  EXPECT_NEAR((at5 - start).x(), -0.05, 0.005);
  EXPECT_NEAR((at5 - start).y(), -0.08, 0.005);
  EXPECT_NEAR((at5 - start).z(), 0.04, 0.005);
  // A lagging sensor asking for t = 2 s after the clock reached 5 s gets the state of 2 s, the
  // same as a world that only ever went to 2 s.
  world.state_at(2'000'000'000, d.get());
  gs::World fresh(scene("handover.xml"));
  auto f = fresh.make_data();
  fresh.state_at(2'000'000'000, f.get());
  EXPECT_EQ(world.body_pose(d.get(), box).translation(), fresh.body_pose(f.get(), box).translation());
  EXPECT_DOUBLE_EQ(d->time, 2.0);
}

// The handover's hand path moves as a whole by one seeded offset, and the box welded to it with it:
// at 5 s the box is where the plain world has it plus the offset, still held (no jump, no drop).
TEST(SimWorld, PathJitterMovesTheHandAndTheBoxItHoldsTogether) {
  auto box_at = [](std::uint64_t seed, double jitter, std::int64_t t) {
    gs::WorldOptions o;
    o.seed = seed;
    o.path_jitter_m = jitter;
    gs::World world(scene("handover.xml"), o);
    auto d = world.make_data();
    world.state_at(t, d.get());
    return std::make_pair(Eigen::Vector3d(world.body_pose(d.get(), world.body_id("obj_box")).translation()),
                          Eigen::Vector3d(world.body_pose(d.get(), world.body_id("hand")).translation()));
  };
  const auto plain0 = box_at(0, 0, 0), plain5 = box_at(0, 0, 5'000'000'000);
  const auto moved0 = box_at(7, 0.05, 0), moved5 = box_at(7, 0.05, 5'000'000'000);
  const Eigen::Vector3d d = moved0.second - plain0.second;  // the hand's offset
  EXPECT_GT(d.norm(), 0.005);
  EXPECT_LE(d.cwiseAbs().maxCoeff(), 0.05 + 1e-9);
  EXPECT_LT((moved0.first - plain0.first - d).norm(), 1e-6);  // the box starts moved with it
  EXPECT_LT((moved5.second - plain5.second - d).norm(), 1e-9);
  EXPECT_LT((moved5.first - plain5.first - d).norm(), 0.002);  // and is carried the same way
  EXPECT_GT((box_at(8, 0.05, 0).second - moved0.second).norm(), 1e-3);  // another seed, another offset
}

// keep_apart: the binpick bin's parts drawn with +-3 cm and any yaw. Most seeds put a part into
// the bin's wall or into another part (seed 10: MuJoCo then reset the whole simulation in the
// cell's run, arm and all); with keep_apart no part of seeds 1-20 goes into another or into the
// scenery by more than 0.5 mm. Without pose jitter nothing moves.
TEST(SimWorld, KeepApartRedrawsPartsThatWouldGoIntoEachOther) {
  auto deepest = [](std::uint64_t seed, bool apart) {
    gs::WorldOptions o;
    o.seed = seed;
    o.pose_jitter_m = 0.03;
    o.yaw_jitter_deg = 180;
    o.keep_apart = apart;
    gs::World world(scene("binpick_ur10e.xml"), o);
    return world.with_data([&](const mjModel* m, mjData* d) {
      mj_forward(m, d);
      double worst = 0;
      for (int c = 0; c < d->ncon; ++c) {
        const int b1 = m->body_rootid[m->geom_bodyid[d->contact[c].geom1]];
        const int b2 = m->body_rootid[m->geom_bodyid[d->contact[c].geom2]];
        const auto free = [&](int b) { return m->body_jntadr[b] >= 0 && m->jnt_type[m->body_jntadr[b]] == mjJNT_FREE; };
        if (free(b1) || free(b2)) worst = std::min(worst, static_cast<double>(d->contact[c].dist));
      }
      return -worst;
    });
  };
  int overlapping = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    overlapping += deepest(seed, false) >= 0.0005;
    EXPECT_LT(deepest(seed, true), 0.0005) << "seed " << seed;
  }
  EXPECT_GE(overlapping, 10);  // without it most of the twenty seeds have a part in the bin's wall
  // Without jitter nothing moves, apart or not.
  std::vector<Eigen::Vector3d> a, b;
  gs::World plain(scene("binpick_ur10e.xml"));
  gs::WorldOptions still;
  still.keep_apart = true;
  still.light_jitter = 0.1;  // randomised, but no pose jitter
  gs::World kept(scene("binpick_ur10e.xml"), still);
  for (const auto& obj : plain.objects()) {
    auto d1 = plain.make_data(), d2 = kept.make_data();
    plain.state_at(0, d1.get());
    kept.state_at(0, d2.get());
    EXPECT_LT((plain.body_pose(d1.get(), obj.body).translation() - kept.body_pose(d2.get(), obj.body).translation()).norm(),
              1e-12)
        << obj.id;
  }
}

// path_start: the world begins that far into the hand's path, the box already in the hand there
// (no jump of the welded box at the start): its pose at 0 of a late start is the pose at 12 s of
// the plain world.
TEST(SimWorld, PathStartBeginsWithTheHandAndTheBoxWhereThePathIsThen) {
  gs::World plain(scene("handover.xml"));
  auto d = plain.make_data();
  plain.state_at(12'000'000'000, d.get());
  const Eigen::Vector3d box12 = plain.body_pose(d.get(), plain.body_id("obj_box")).translation();
  gs::WorldOptions o;
  o.path_start_s = 12;
  gs::World late(scene("handover.xml"), o);
  auto l = late.make_data();
  late.state_at(0, l.get());
  EXPECT_LT((late.body_pose(l.get(), late.body_id("obj_box")).translation() - box12).norm(), 0.003);
  late.state_at(100'000'000, l.get());  // and it stays in the hand
  plain.state_at(12'100'000'000, d.get());
  EXPECT_LT((late.body_pose(l.get(), late.body_id("obj_box")).translation() -
             plain.body_pose(d.get(), plain.body_id("obj_box")).translation()).norm(), 0.003);
}

TEST(SimWorld, RandomisationIsSeeded) {
  auto pose_of = [](std::uint64_t seed) {
    gs::WorldOptions o;
    o.seed = seed;
    o.pose_jitter_m = 0.05;
    o.yaw_jitter_deg = 90;
    gs::World world(scene("ur5_kinect.xml"), o);
    auto d = world.make_data();
    world.state_at(0, d.get());
    return world.body_pose(d.get(), world.body_id("obj_wood_cube")).matrix().eval();
  };
  EXPECT_EQ(pose_of(3), pose_of(3));
  EXPECT_GT((pose_of(3) - pose_of(4)).norm(), 1e-3);
  const Eigen::Vector3d jitter = pose_of(3).block<3, 1>(0, 3) - Eigen::Vector3d(0.4, 0.2, 0.22);
  EXPECT_LE(std::abs(jitter.x()), 0.05);
  EXPECT_LE(std::abs(jitter.y()), 0.05);
}

TEST(SimWorld, PlacedObjectsAreWhereTheyWereToldAndUnknownOnesAreAnError) {
  gs::WorldOptions o;
  o.place.push_back({"wood_cube", 0.35, -0.1, 90});
  gs::World world(scene("ur5_kinect.xml"), o);
  auto d = world.make_data();
  world.state_at(0, d.get());
  const Eigen::Isometry3d p = world.body_pose(d.get(), world.body_id("obj_wood_cube"));
  EXPECT_NEAR(p.translation().x(), 0.35, 1e-9);
  EXPECT_NEAR(p.translation().y(), -0.1, 1e-9);
  EXPECT_NEAR(p.translation().z(), 0.22, 0.005) << "the height stays the scene's";
  EXPECT_NEAR(std::atan2(p.linear()(1, 0), p.linear()(0, 0)), M_PI / 2, 1e-6);
  gs::WorldOptions bad;
  bad.place.push_back({"no_such_object", 0, 0, 0});
  try {
    gs::World w(scene("ur5_kinect.xml"), bad);
    FAIL() << "no error";
  } catch (const gs::SimError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot place 'no_such_object'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("wood_cube"), std::string::npos) << "names the objects there are";
  }
}

TEST(SimMounts, EyeInHandBodyMountEqualsTheFlangeCameraAndTheRigKeepsItsBaseline) {
  auto pose = [](const std::string& type, const std::string& file, const std::string& mount) {
    auto runner = sim_test::plugin_node(type);
    runner.resources(sim_test::world(scene(file))).params("{" + mount + ", count: 1, width: 64, height: 48, masks: false}");
    const auto r = runner.run();
    EXPECT_TRUE(r.ok) << r.error;
    const auto pose = runner.outputs("sensor_pose").at(0).get<Eigen::Isometry3d>();
    // The ground truth carries the same sensor pose.
    const auto& gt = runner.outputs("ground_truth").at(0).get<graspflow::GroundTruth>();
    EXPECT_LT((gt.world_T_sensor.matrix() - pose.matrix()).norm(), 1e-12);
    for (const auto& o : gt.objects)
      EXPECT_LT(((gt.world_T_sensor * o.pose_sensor).matrix() - o.pose_world.matrix()).norm(), 1e-9) << o.id;
    return pose;
  };
  // tool0 (the UR10e flange at the shot pose) looks down (z down); its camera eye_in_hand is the
  // same optical frame 75 mm beside the flange axis (out of the gripper's way).
  const auto on_body = pose("sim_mono_camera", "binpick_ur10e.xml", "body: tool0, fovy: 19.96, offset: [0.075, 0, 0, 0, 0, 0]");
  const auto on_camera = pose("sim_mono_camera", "binpick_ur10e.xml", "camera: eye_in_hand");
  EXPECT_LT((on_body.matrix() - on_camera.matrix()).norm(), 1e-6);
  EXPECT_LT((on_body.linear().col(2) - Eigen::Vector3d(0, 0, -1)).norm(), 1e-6);
  // An offset moves the sensor in the mount's frame: 5 cm along the optical axis = 5 cm down.
  const auto offset = pose("sim_mono_camera", "binpick_ur10e.xml", "body: tool0, fovy: 19.96, offset: [0.075, 0, 0.05, 0, 0, 0]");
  EXPECT_NEAR(on_body.translation().z() - offset.translation().z(), 0.05, 1e-9);
  // Handover rig: the ToF sits 6 cm to the right of the lab camera, axes parallel.
  const auto lab = pose("sim_mono_camera", "handover.xml", "camera: lab_camera");
  const auto tof = pose("sim_tof_camera", "handover.xml", "camera: tof");
  const Eigen::Isometry3d lab_T_tof = lab.inverse() * tof;
  EXPECT_LT((lab_T_tof.translation() - Eigen::Vector3d(0.06, 0, 0)).norm(), 1e-6);
  EXPECT_LT((lab_T_tof.linear() - Eigen::Matrix3d::Identity()).norm(), 1e-6);
}
