# The real Kinect v2 through iai_kinect2's kinect2_bridge (ROS 1) as the cell's camera
# (cells/ur5_table.yaml, camera=kinect2):
#   roslaunch kinect2_bridge kinect2_bridge.launch        # on the camera PC, with its own roscore
#   ROS_MASTER_URI=http://<that PC>:11311 graspflow run graphs/ur5_kinect_sift.yaml --set camera=kinect2
# The bridge's `qhd` (960x540) colour and the depth registered to it, with the colour camera's
# calibration on camera_info, as [UR5-Kinect] used them; `--set kinect2=/kinect2/hd` takes the
# 1920x1080 topics, `/kinect2/sd` the 512x424 depth-camera ones. The bridge's optical frame
# (kinect2_rgb_optical_frame) is the cell's kinect_optical: replace that frames entry of
# cells/ur5_table.yaml by the calibrated extrinsics, or name the robot's tf tree
# (`- {tf: tf}` with a ros_tf resource, plugins/ros/README.md).
# No ground truth on a real camera: the evaluation nodes are off (truth=none).
description: ur5_kinect cell - the real Kinect v2 through kinect2_bridge's ROS topics
args: {kinect2: /kinect2/qhd, truth: none}
nodes:
  kinect: {type: ros_image, params: {topic: "${kinect2}/image_color_rect", depth_topic: "${kinect2}/image_depth_rect",
                                     queue_size: 2, timeout_s: 10}}
frames:
  - {parent: kinect_optical, child: kinect2_rgb_optical_frame}
