# The 2D detections of one image (graspflow::Detections), for graphs and tools where vision_msgs
# is not available. header.stamp is the image's acquisition time, header.frame_id its optical frame.
std_msgs/Header header
uint32 image_width    # 0 when unknown
uint32 image_height
Detection[] items
