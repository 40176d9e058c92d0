%YAML:1.0
---
# The textured box of OpenCV's box.png (324x223; the box fills it up to a dark margin of ~3 px) as
# it lies in box_in_scene.png (512x384), labelled by hand from enlarged crops of the photograph:
# the corners of the box, in pixels, in the order of box.png's top-left, top-right, bottom-right,
# bottom-left.
#
# - top_left is seen: the white border's corner.
# - bottom_left lies behind the edge of the plastic bag: where the visible left and bottom edges,
#   extended, meet.
# - top_right and bottom_right lie under the rice box's side face: the bottom edge is seen up to
#   x ~ 258 and ends ~19 px right of the cookie photograph's bottom-right corner (seen at
#   (243, 282); box.png's text panel right of the photograph is 37 of its pixels wide); the right
#   edge is then drawn nearly upright, as the photograph's right edge is, to the visible top edge.
#   These two are good to about 4 px.
#
# The box's centre is where the diagonals cross (the centre of box.png seen through the
# perspective), ~ (183, 221).
image: box_in_scene.png
model_image: box.png
corners: [[119, 162], [260, 180], [262, 293], [92, 270]]
