# The real WAM + BarrettHand through Barrett's ROS 1 wam_node (plugins/ros README "WAM over ROS"):
# --set robot=wam [--set master=http://wam-pc:11311]. Only verified against the fake wam_node.
description: handover arm - the real WAM and BarrettHand over wam_node
args: {master: ""}
resources:
  wam:  {type: wam_arm, params: {model: wam, tcp_offset: 0.16, master_uri: "${master}"}}
  hand: {type: barrett_hand, params: {master_uri: "${master}"}}
