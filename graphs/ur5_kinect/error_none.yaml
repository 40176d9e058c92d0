# No ground truth (recorded frames, or --set truth=none): nothing to measure the located cube
# against; the located poses are what the graph writes (its `results` JSON lines).
description: ur5_kinect - no position error without ground truth
