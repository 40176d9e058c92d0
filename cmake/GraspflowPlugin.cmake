# graspflow_add_plugin(NAME SOURCES... [LIBS ...] [OUTPUT_DIR DIR])
#
# Builds the plugin library libgraspflow_<NAME>.so (target graspflow_<NAME>). The loader only
# considers files named libgraspflow_*.so, hence the fixed prefix. Plugins link the SDK headers
# (graspflow::sdk) and their own dependencies (LIBS), never the core: the core is already in the
# process that loads them, and a second copy would have its own registries and statics.
#
# This file is used in two places:
#  - in the graspflow source tree, where plugins go to the build tree's plugin directory (which
#    the CLI searches) and are installed into lib/graspflow/plugins; a plugin given OUTPUT_DIR is
#    a test plugin and is neither put there nor installed;
#  - installed with the SDK (find_package(graspflow)), where an out-of-tree plugin is built into
#    the project's library output directory and installed only if the project says so.
function(graspflow_add_plugin name)
  cmake_parse_arguments(P "" "OUTPUT_DIR" "SOURCES;LIBS" ${ARGN})
  if(NOT P_SOURCES)
    message(FATAL_ERROR "graspflow_add_plugin(${name}): no SOURCES given")
  endif()
  set(target graspflow_${name})
  add_library(${target} MODULE ${P_SOURCES})
  # graspflow_sdk exists only inside the graspflow build; the installed package names it graspflow::sdk.
  if(TARGET graspflow_sdk)
    set(in_tree TRUE)
    target_link_libraries(${target} PRIVATE graspflow_sdk ${P_LIBS})
  else()
    set(in_tree FALSE)
    target_link_libraries(${target} PRIVATE graspflow::sdk ${P_LIBS})
  endif()
  # Hidden visibility: only the descriptor that GRASPFLOW_PLUGIN exports is visible, so two
  # plugins with equally named internals cannot bind to each other's symbols.
  set_target_properties(${target} PROPERTIES PREFIX "lib" CXX_VISIBILITY_PRESET hidden)
  if(P_OUTPUT_DIR)
    set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${P_OUTPUT_DIR})
  elseif(GRASPFLOW_PLUGIN_OUTPUT_DIR)
    set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${GRASPFLOW_PLUGIN_OUTPUT_DIR})
  endif()
  if(in_tree AND NOT P_OUTPUT_DIR)
    # A relative destination, so that `cmake --install --prefix P` puts the plugin under P (an
    # absolute one, like GRASPFLOW_INSTALL_PLUGIN_DIR, would ignore --prefix). The installed core
    # finds it relative to itself: <libdir>/graspflow/plugins.
    install(TARGETS ${target} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/graspflow/plugins)
  endif()
  if(COMMAND graspflow_warnings)
    graspflow_warnings(${target})
  endif()
endfunction()
