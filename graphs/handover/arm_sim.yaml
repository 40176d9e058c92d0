# The simulated WAM + BarrettHand (MuJoCo); the scene holds the box welded to the user's hand until
# the closing fingers touch it.
description: handover arm - the simulated WAM and BarrettHand
resources:
  wam:  {type: sim_arm, params: {world: world, model: wam, tcp_offset: 0.16}}
  hand: {type: sim_gripper, params: {world: world, model: barrett_hand}}
