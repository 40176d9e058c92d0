# No ground truth (recorded frames, or --set truth=none): no grasp outcome is measured; the arm's
# own report (`grasp_holding`: the gripper closed on something) is all a run says about the pick.
description: ur5_kinect cell - no grasp outcome without ground truth
