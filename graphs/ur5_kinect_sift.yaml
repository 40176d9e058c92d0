graph: ur5_kinect_sift
description: UR5 + Robotiq 2F-85 picks the textured wood cube that the Kinect v2 sees (SIFT + Lowe view clustering, seed 001 / seed 000)
# Simulated by default. Real robot: --set arm.backend=ur --set arm.host=<controller IP>
# (docs/setups/ur5_kinect.md; the camera then comes from a real driver instead of 'kinect').
include: [cells/ur5_table.yaml, ur5_kinect/sift_locate.yaml]
nodes:
  # The thesis' pick: ready -> open -> Cartesian (1 cm steps) to z + 0.27 -> descend -> close -> ready.
  arm:    {type: ur5_robotiq_sink, params: {backend: ideal, pregrasp_height: 0.27}}
  # Success means the cube really left the table in the physics (DESIGN §8).
  lifted: {type: grasp_outcome, params: {object: wood_cube, lift_height: 0.05, hold_time: 1.0}}
  draw:   {type: draw_detections, params: {path: ur5_kinect_sift.png}}
edges:
  - {from: locate.targets, to: arm.target, queue: 1, policy: latest}
  - kinect.ground_truth -> lifted.ground_truth
  - kinect.rgb -> draw.image
  - find.objects -> draw.objects
  - locate.objects -> draw.located
  - kinect.ground_truth -> draw.ground_truth
