graph: hsv_in_photo
description: A photograph through hsv_segmentation; the blobs found as JSON lines (color_photos_test)
# graspflow run plugins/color/tests/graphs/hsv_in_photo.yaml --set image=$PWD/smarties.png \
#     --set 'hsv.lower=[95, 100, 80]' --set 'hsv.upper=[130, 255, 255]' --set out=blobs.jsonl
# `image` is relative to this folder unless absolute; `out` to the working directory.
args: {image: ~, out: blobs.jsonl}
nodes:
  photo: {type: image_files, params: {path: "${image}", mode: bgr8}}
  hsv:   {type: hsv_segmentation, params: {keep: all, min_area: 200, id: blob}}
  log:   {type: json_writer, params: {path: "${out}"}}
edges:
  - photo.image -> hsv.image
  - hsv.objects -> log.objects
