// The calibration plugin: nodes that apply calibration files to images. The calibration itself
// (boards, intrinsics, files) is graspflow_calibration_lib and the `graspflow calibrate` verb.
#include "graspflow/plugin.hpp"
#include "board_capture.hpp"
#include "hand_eye_capture.hpp"
#include "nodes.hpp"

namespace gc = graspflow::calibration;

GRASPFLOW_PLUGIN("calibration", "0.1.0",
                 GRASPFLOW_NODE(gc::Undistort, "undistort"),
                 GRASPFLOW_NODE(gc::Rectify, "rectify"),
                 GRASPFLOW_NODE(gc::HandEyeCapture, "hand_eye_capture"),
                 GRASPFLOW_NODE(gc::BoardCapture, "board_capture"))
