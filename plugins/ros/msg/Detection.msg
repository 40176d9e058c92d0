# One 2D detection in an image (graspflow::Detection without its mask).
int32 class_id        # -1 when the detector has no classes
string label
float64 score
# Axis-aligned box: top-left corner and size, pixels.
float64 x
float64 y
float64 width
float64 height
# Oriented box: centre and size in pixels, angle in degrees as OpenCV's RotatedRect measures it.
# rotated_width = rotated_height = 0 when the detector gives no orientation.
float64 rotated_cx
float64 rotated_cy
float64 rotated_width
float64 rotated_height
float64 rotated_angle
