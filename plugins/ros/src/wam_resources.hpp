// The resource types of Barrett's WAM and BarrettHand over ROS (wam_arm.hpp, barrett_hand.hpp),
// registered in plugin.cpp; declared apart so that the plugin's descriptor needs no ROS header.
#pragma once

#include "graspflow/plugin.hpp"

namespace graspflow::rosnode::wam {
ResourceType wam_arm_type();       // wam_arm
ResourceType barrett_hand_type();  // barrett_hand
}  // namespace graspflow::rosnode::wam
