# One shot (the default of graphs/binpick_ur10e.yaml): each part's grasp height is the bin floor's
# plus its class's height (detections_to_grasps' surface_z and heights). depth=two_shot measures it.
description: binpick_ur10e - one shot, the parts' height from the bin floor
