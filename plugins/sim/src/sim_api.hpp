// Symbol visibility of libgraspflow_sim_world.so. The library is shared so that every plugin of
// a process (sim sensors, the arms plugin's sim backend) sees one World registry; it is built
// with hidden visibility and exports exactly what is marked GRASPFLOW_SIM_API.
#pragma once

#if defined(__GNUC__) || defined(__clang__)
#define GRASPFLOW_SIM_API __attribute__((visibility("default")))
#else
#define GRASPFLOW_SIM_API
#endif
