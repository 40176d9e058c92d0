# Plugins for the framework's tests. test_nodes goes to its own directory; the broken ones to
# another, so that a normal search path never meets them.
graspflow_add_plugin(test_nodes SOURCES test_nodes.cpp OUTPUT_DIR ${GRASPFLOW_TEST_PLUGIN_DIR})
graspflow_add_plugin(bad_abi SOURCES bad_abi.cpp OUTPUT_DIR ${GRASPFLOW_BROKEN_PLUGIN_DIR}/abi)
graspflow_add_plugin(duplicate SOURCES duplicate.cpp OUTPUT_DIR ${GRASPFLOW_BROKEN_PLUGIN_DIR}/duplicate)
graspflow_add_plugin(not_a_plugin SOURCES not_a_plugin.cpp OUTPUT_DIR ${GRASPFLOW_BROKEN_PLUGIN_DIR}/none)
