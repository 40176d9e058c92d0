graph: ur5_kinect_sift
description: UR5 + Robotiq 2F-85 picks the textured wood cube that the Kinect v2 sees (SIFT + Lowe view clustering, [UR5-Kinect] / [ToF-handover])
# Simulated by default. Real robot: --set robot=ur --set ur_host=<controller IP>. Recorded frames
# instead of the simulated Kinect: --set camera=files --set frames=DIR (no ground truth then, so no
# pose_error / grasp_outcome / true centres on the picture); docs/setups/ur5_kinect.md.
# The located cube and the grasp targets go to `results` (JSON lines, plugins/io README), e.g.
# for a robot program that tails the file: --set results=PATH.
args: {results: ur5_kinect_sift.jsonl}
include: [cells/ur5_table.yaml, cells/ur5_arm.yaml, ur5_kinect/sift_locate.yaml, "ur5_kinect/draw_truth_${truth}.yaml"]
nodes:
  draw:    {type: draw_detections, params: {path: ur5_kinect_sift.png}}
  results: {type: json_writer, params: {path: "${results}"}}
edges:
  # queue 1, latest: the arm takes the newest target when it is ready, never a backlog
  - {from: locate.targets, to: arm.target, queue: 1, policy: latest}
  - kinect.image -> draw.image
  - find.objects -> draw.objects
  - locate.objects -> draw.located
  - locate.objects -> results.objects
  - locate.targets -> results.targets
