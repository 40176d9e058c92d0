graph: sim_binpick_eye_in_hand
description: The binpick_ur10e cell's eye-in-hand camera (mounted on tool0) at the shot pose over the bin
nodes:
  camera: {type: sim_mono_camera, params: {scene: ../plugins/sim/scenes/binpick_ur10e.xml, body: tool0, fovy: 19.96, encoding: bgr8}}
  view: {type: sim_view_stats, params: {prefix: "eye_in_hand.", min_visible: 0.3}}
edges:
  - camera.ground_truth -> view.ground_truth
