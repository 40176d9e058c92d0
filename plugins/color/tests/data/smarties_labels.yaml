%YAML:1.0
---
# Smarties of one colour in OpenCV's smarties.png (413x356), labelled by hand from enlarged crops:
# each disc's centre, halfway between its leftmost and rightmost and its top and bottom edge
# pixels (read to about half a pixel). `count` is how many of that colour the photograph shows,
# including any cut by the border, which is not labelled.
#
# Orange is not here: the lower halves of the orange smarties are saturated to hue 0, the hue of
# the red ones, so no HSV range separates them.
colours:
  - name: blue
    lower: [95, 100, 80]
    upper: [130, 255, 255]
    count: 3
    centres: [[377.3, 81.8], [347.6, 238.2], [294.5, 320.6]]
  - name: green
    lower: [50, 100, 80]
    upper: [80, 255, 255]
    count: 3
    centres: [[268.9, 117.7], [385.8, 170.8]]
