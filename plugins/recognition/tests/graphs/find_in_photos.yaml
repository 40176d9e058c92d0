graph: find_in_photos
description: Photographs through SIFT and the view-cluster recogniser; what was found as JSON lines (recognition_photos_test)
# graspflow train-views box.png -o box.yml.gz --name box
# graspflow run plugins/recognition/tests/graphs/find_in_photos.yaml --set images=$PWD/box_in_scene.png \
#     --set model=$PWD/box.yml.gz --set out=found.jsonl
# `images` (a file, folder or glob) and `model` are relative to this folder unless absolute; `out`
# to the working directory. SIFT runs with its defaults, as train-views does without options, so
# both compute the same features.
args: {images: ~, model: ~, out: found.jsonl, min_inliers: 10}
nodes:
  photo: {type: image_files, params: {path: "${images}", mode: bgr8}}
  sift:  {type: sift_features}
  find:  {type: view_cluster_recognizer, params: {model: "${model}", min_inliers: "${min_inliers}"}}
  log:   {type: json_writer, params: {path: "${out}"}}
edges:
  - photo.image -> sift.image
  - sift.features -> find.features
  - find.objects -> log.objects
  - find.detections -> log.detections
