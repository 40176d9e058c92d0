graph: handover_bench
description: the handover perception (graphs/handover/perception.yaml) on recorded SR4000 clouds and lab images
# Timed by handover_bench ([ToF-handover]: >= 30 fps with ROI tracking on 2 cores, <= 50 ms from
# the lab frame to the arm command), against the same graph with sift.roi_tracking off. `lab` and
# `tof` are the benchmark's own replay sources (registered by handover_bench, not a plugin): the
# frames rendered once by graphs/handover/cell.yaml's two cameras, in turn, with their timestamps.
# `probe` stands where the arm's target input is (graphs/handover_tof_wam.yaml) and records when
# each frame's targets arrive. The frames are the cell's (graphs/handover/cell.yaml); no arm.
include: [../../graphs/handover/perception.yaml]
nodes:
  lab:   {type: handover_lab_replay}
  tof:   {type: handover_tof_replay}
  probe: {type: handover_target_probe}
edges:
  # Two free-running 30 fps cameras are never more than a frame apart: the ToF replay emits frame
  # i + 1 once the lab replay has emitted frame i (a back edge holds no frame; it only paces).
  # Without it the ToF replay, which does nothing but copy, could run up to max_in_flight frames
  # ahead of the lab images, and to_lab's max_skew_ms would drop their depth as stale.
  - {from: lab.image, to: tof.after, back_edge: true}
  - {from: locate.targets, to: probe.targets, queue: 1, policy: latest}
frames:
  - {parent: world, child: wam_base, translation: [0.15, 0, 1.146]}
  - {parent: world, child: lab_optical, translation: [0.9, -0.9, 1.4],
     quaternion: [-0.822464136247545, -0.13346889028179032, 0.08857147568643885, 0.5457965679703874]}
  - {parent: lab_optical, child: tof_optical_origin, file: ../../graphs/calibration/handover_tof_lab.yaml, key: left_T_right}
