// eval: accuracy against ground truth, and pictures of what a graph found.
#include "eval_nodes.hpp"

GRASPFLOW_PLUGIN("eval", "0.1.0", graspflow::eval::pose_error_type(), graspflow::eval::draw_detections_type())
