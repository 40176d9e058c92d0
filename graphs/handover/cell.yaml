# The handover cell ([ToF-handover], docs/references.md): the Barrett WAM + BarrettHand on its
# pedestal, the SR4000 ToF and the mono lab camera fixed to each other on one rig, the user's hand
# carrying the printed box on a slow loop and then holding it still (plugins/sim/scenes/handover.xml).
#
# Frames: wam_base is the WAM's DH frame 0 (its shoulder), world (0.15, 0, 1.146). The lab
# camera's optical frame in the world is the scene's rig pose (x right, y down, z forward); the
# paper located the robot in the camera with a chessboard on the WAM and hand-tuned the offset
# (§III) — on a real cell replace this entry by a calibrated one (docs/calibration.md). The ToF
# cloud's origin in the lab camera comes from the stereo calibration of the lab image against the
# virtual camera's infrared image (§II.A; tools/calibrate_sim_cells.sh, plugins/tof).
description: handover cell - the world, frames and the simulated SR4000 + lab camera
args: {seed: 0, path_jitter: 0.0, path_start: 0.0, realism: realistic}
resources:
  world: {type: sim_world, params: {scene: ../../plugins/sim/scenes/handover.xml, seed: "${seed}",
                                    path_jitter: "${path_jitter}", path_start: "${path_start}"}}
frames:
  - {parent: world, child: wam_base, translation: [0.15, 0, 1.146]}
  - {parent: world, child: lab_optical, translation: [0.9, -0.9, 1.4],
     quaternion: [-0.822464136247545, -0.13346889028179032, 0.08857147568643885, 0.5457965679703874]}
  - {parent: lab_optical, child: tof_optical_origin, file: ../calibration/handover_tof_lab.yaml, key: left_T_right}
  - {parent: tof_optical_origin, child: tof_optical, translation: [0, 0, -0.02], quaternion: [0, 0, 0, 1]}
nodes:
  # Both at about 30 fps ([ToF-handover] §I). live: while the arm moves (and the clock runs), the
  # frames a running camera would have taken meanwhile are skipped, so each loop of the approach
  # sees the box where it is now. realism=realistic (the default) makes the SR4000 realistic
  # (docs/simulator.md): integration time, saturation, multipath, and its own free-running clock
  # (a phase drawn from the seed, 30 ppm drift, stamped 10 ms after the capture), so its frames
  # meet the lab camera's at any skew; realism=ideal: stamped on the simulation's 1/30 s grid, as
  # the lab camera is.
  tof: {type: sim_tof_camera, params: {camera: tof, fps: 30, seed: "${seed}", live: true, realism: "${realism}"}}
  # The Point Grey mono lab camera. realism=realistic (the default): the images come through a real
  # 640x480 camera's lens (sim_mono_camera's default distortion, k1 -0.28: up to 50 px at the
  # corners at this field of view), with noise by brightness, exposure drift and the moving hand's
  # motion blur over a 10 ms exposure (docs/simulator.md); they carry the lab camera's calibration
  # (tools/calibrate_sim_cells.sh), with which perception undistorts them. realism=ideal: the
  # pinhole render with 2 grey levels of noise.
  lab: {type: sim_mono_camera, params: {camera: lab_camera, fps: 30, noise: 2.0, seed: "${seed}", live: true,
                                        realism: "${realism}", calibration: ../calibration/handover_lab_camera.yaml}}
