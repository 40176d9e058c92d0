graph: binpick_ur10e
description: UR10e + OnRobot RG6 with a wrist camera picks the parts from the bin one by one - YOLO, Canny + Hough orientation, picking point on the bin floor, intermediate station, re-detection, head down into the pattern ([UR10e-binpick] §6)
# graspflow run graphs/binpick_ur10e.yaml --stats             one bin, the parts as the scene has them
# graspflow run graphs/binpick_ur10e.yaml --set seed=3 --set pose_jitter=0.03 --set yaw_jitter=180
# graspflow run graphs/binpick_ur10e.yaml --set depth=two_shot --set pick.two_shot=true   the two-shot variant
# graspflow run graphs/binpick_ur10e.yaml --set realism=ideal    the wrist camera as a pinhole render
args: {seed: 0, pose_jitter: 0.0, yaw_jitter: 0.0, fps: 5, mode: station, depth: floor, realism: realistic}
include: [binpick_ur10e/cell.yaml, binpick_ur10e/perception.yaml, binpick_ur10e/arm_sim.yaml, "binpick_ur10e/depth_${depth}.yaml"]
resources:
  # The shot poses put the wrist camera (75 mm along the flange's x) over the bin's and the
  # station's centre, not the flange: from the arm model's shot pose 6 cm of the bin were out of
  # the picture, and the parts lying there were never picked.
  # Released on the station with the part's axis where it was held (6 mm above the plate: it is set
  # down, not dropped, so it stays where the arm put it).
  # Held 15 mm towards the tail for the pattern, so the head hangs below the tilted RG6's body;
  # released with the head 1 mm above the socket's floor (the head's end is 49 mm below the TCP;
  # 0.045-0.055 all stand in plugins/sim/tests/sim_binpick_test.cpp). Closed more than 4 mm wider
  # than the part (two screws side by side): put back, and the next frame decides again. 5 s on the
  # station without a target: the part goes back into the bin. The lighter and the pen fit no
  # socket: they are laid down in the tray's lanes, head towards +x. The jaws open 1 cm wider than
  # the part (at least 18 mm): a 40 mm opening came down on a neighbour in most of a full bin.
  # What goes back into the bin is dropped 5 cm above its floor (from 14 cm screws sank into the
  # 1 cm floor and stuck there).
  # Every descent onto a part stops where the fingers press on something with 30 N for 2 s (a
  # jaw on a neighbour that does not give way): the arm backs off and that spot waits 3 picks or
  # 30 s (the sink then takes its next candidate). In the physics a jaw brushing past a part peaks
  # at 5-25 N (plugins/sim/tests/sim_binpick_test.cpp prints each descent's peak and time above
  # 30 N); with the guard off, one pushing a part aside pressed 30-65 N for up to 1.4 s and a jaw
  # stalled on a part 45-95 N for 18 s and 61 s, and the second stall had ended a whole run
  # with the arm faulted. (At 20 ms one bin stopped 15 descents that would have pushed through.)
  pick: {type: station_pick, params: {mode: "${mode}", bin_shot_tcp: [0.525, -0.25, 0.635, 0], station_shot_tcp: [0.525, 0.12, 0.635, 0],
                                      station_release_height: 0.006, place_grasp_offset: 0.015,
                                      place_height: 0.05, held_width_tolerance: 0.004, station_timeout: 5,
                                      flat_labels: [lighter, marker], tray_origin: [0.55, 0.35, 0.01],
                                      open_width: 0.018, bin_drop_height: 0.06, contact_force: 30, contact_time: 2}}
nodes:
  # max_age 0: the camera streams while the arm moves; station_pick itself ignores every frame
  # taken before its last motion ended (arm_stale in the report).
  arm:    {type: arm_pick_sink, params: {arm: ur10e, gripper: gripper, strategy: pick, max_grasps: 0, max_age: 0, candidates: 3}}
  # At the end: which parts stand in the pattern's slots, head down, and which lie in the tray, head to +x.
  placed: {type: placement_outcome, params: {world: world}}
edges:
  - {from: to_grasps.targets, to: arm.target, queue: 1, policy: latest}
  - arm.state -> placed.state
