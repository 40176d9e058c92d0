# The simulated UMI RT100 + two-finger gripper in the cell's world (robot=sim, the default). The
# workspace box keeps the TCP above the table top (z = 0 in rt100_base) and within the reach.
description: stereo_rt100 cell - simulated RT100 and gripper
resources:
  rt100:   {type: sim_arm, params: {world: world, model: rt100, tcp_offset: 0.09,
                                    workspace_min: [-0.6, -0.6, -0.05], workspace_max: [0.6, 0.6, 0.8]}}
  gripper: {type: sim_gripper, params: {world: world, model: rt100_gripper}}
