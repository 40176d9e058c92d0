# Image files through a classic OpenCV step to image files: blur, Canny, one PNG per frame, and
# the frame times as JSON lines.
#   graspflow run plugins/io/tests/graphs/edges_to_png.yaml --set images=shots --set out=edges
graph: io_edges_to_png
description: image_files -> gaussian_blur -> canny_edges -> image_writer (+ blurred frames as a video)
args: {images: images, out: out}
nodes:
  files: {type: image_files, params: {path: "${images}", fps: 10}}
  blur: {type: gaussian_blur, params: {kernel: 5}}
  edges: {type: canny_edges, params: {low: 50, high: 150}}
  save: {type: image_writer, params: {path: "${out}/edges_{frame:3}.png"}}
  movie: {type: image_writer, params: {path: "${out}/blurred.avi", fps: 10}}
edges:
  - files.image -> blur.image
  - blur.image -> edges.image
  - edges.edges -> save.image
  - blur.image -> movie.image
