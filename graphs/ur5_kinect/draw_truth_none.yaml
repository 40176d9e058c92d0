# No ground truth (recorded frames, or --set truth=none): the annotated image shows what was found
# and located, without true centres.
description: ur5_kinect - annotated image without ground truth
