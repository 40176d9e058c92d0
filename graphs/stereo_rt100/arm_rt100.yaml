# The real UMI RT100 on its controller's RS-232 line (robot=rt100): --set device=/dev/ttyUSB0.
# The arm's encoders must have been zeroed by the controller's own start-up (plugins/arms README,
# "UMI RT100"); the guard and the workspace box are the simulated arm's.
description: stereo_rt100 cell - the RT100 on its serial line
args: {device: /dev/ttyUSB0}
resources:
  rt100:   {type: rt100_arm, params: {model: rt100, device: "${device}", tcp_offset: 0.09,
                                      workspace_min: [-0.6, -0.6, -0.05], workspace_max: [0.6, 0.6, 0.8]}}
  gripper: {type: rt100_gripper, params: {arm: rt100}}
