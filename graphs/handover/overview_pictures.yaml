# The handover run as the lab camera sees it, every frame written to DIR (the grasp picture in
# docs/setups/handover.md):
#   graspflow run graphs/handover_tof_wam.yaml --set overview=pictures --set pictures=DIR
# (The scene's overview camera cannot be used here: a sim camera asking for time t runs the
# physics to t, and at 1 fps it would run the world ahead of the arm.)
description: handover - the lab camera's frames written to DIR
args: {pictures: /tmp/graspflow_handover_pictures}
nodes:
  pictures_writer: {type: image_writer, params: {path: "${pictures}/lab_{frame:4}.png"}}
edges:
  - lab.image -> pictures_writer.image
