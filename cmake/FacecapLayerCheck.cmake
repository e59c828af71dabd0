# The layer check (docs/architecture.md, "Layers"): every project target belongs to a floor, and a
# target may link only targets on floors before its own (or on its own floor, between the libraries
# of one layer). The check is split in two so that it can be tested without configuring the tree:
#   facecap_layer_violations()   pure: a link graph held in variables in, the wrong-way links out;
#                                runs in `cmake -P` scripts on synthetic graphs
#   facecap_check_layers()       configure time: reads the real targets' links (PUBLIC, PRIVATE and
#                                INTERFACE alike), writes the graph to the build tree and fails on
#                                any violation
#
# A graph is a variable prefix P: P_TARGETS lists the project targets, P_LINKS_<target> lists the
# project targets that <target> links.

# The top floor: what no layer may link (the executable's library, test and benchmark support, the
# executables themselves). Every project target whose name is not facecap_LAYER or facecap_LAYER_*
# is on it.
set(FACECAP_TOP_FLOOR app)

# facecap_layer_of(OUT TARGET ORDER...): the layer TARGET belongs to: the longest LAYER in ORDER for
# which TARGET is facecap_LAYER or facecap_LAYER_* (so facecap_structured_light_pcl is
# structured_light), or the top floor.
function(facecap_layer_of out target)
  set(best "${FACECAP_TOP_FLOOR}")
  set(best_length 0)
  foreach(layer IN LISTS ARGN)
    if(target STREQUAL "facecap_${layer}" OR target MATCHES "^facecap_${layer}_")
      string(LENGTH "${layer}" length)
      if(length GREATER best_length)
        set(best "${layer}")
        set(best_length ${length})
      endif()
    endif()
  endforeach()
  set(${out} "${best}" PARENT_SCOPE)
endfunction()

# facecap_floor_of(OUT_LAYER OUT_FLOOR TARGET ORDER...): TARGET's layer and its floor's index, 0 for
# the first layer of ORDER up to the top floor's, the number of layers.
function(facecap_floor_of out_layer out_floor target)
  facecap_layer_of(layer "${target}" ${ARGN})
  set(floors ${ARGN} ${FACECAP_TOP_FLOOR})
  list(FIND floors "${layer}" floor)
  set(${out_layer} "${layer}" PARENT_SCOPE)
  set(${out_floor} "${floor}" PARENT_SCOPE)
endfunction()

# facecap_layer_violations(OUT GRAPH ORDER...): one message per wrong-way link of the graph, in the
# form "TARGET (layer A) links LINK (layer B)"; empty when every link goes down the floors.
function(facecap_layer_violations out graph)
  set(found)
  foreach(target IN LISTS ${graph}_TARGETS)
    facecap_floor_of(own_layer own_floor "${target}" ${ARGN})
    foreach(link IN LISTS ${graph}_LINKS_${target})
      facecap_floor_of(link_layer link_floor "${link}" ${ARGN})
      # Same floor: libraries of one layer (structured_light_pcl on structured_light), or the top
      # floor's executables on its support libraries.
      if(link_floor GREATER own_floor)
        list(APPEND found "${target} (layer ${own_layer}) links ${link} (layer ${link_layer})")
      endif()
    endforeach()
  endforeach()
  set(${out} "${found}" PARENT_SCOPE)
endfunction()

# The project targets defined in DIR and the folders below it.
function(facecap_targets_below out dir)
  get_property(targets DIRECTORY "${dir}" PROPERTY BUILDSYSTEM_TARGETS)
  get_property(subdirs DIRECTORY "${dir}" PROPERTY SUBDIRECTORIES)
  foreach(sub IN LISTS subdirs)
    facecap_targets_below(sub_targets "${sub}")
    list(APPEND targets ${sub_targets})
  endforeach()
  set(${out} ${targets} PARENT_SCOPE)
endfunction()

# The project targets TARGET links, through any keyword. LINK_LIBRARIES holds PUBLIC and PRIVATE
# links, INTERFACE_LINK_LIBRARIES the PUBLIC and INTERFACE ones (and a static library's PRIVATE ones
# as $<LINK_ONLY:...>); aliases (facecap::calib) are resolved to the target they name.
function(facecap_project_links out target project_targets)
  get_target_property(type ${target} TYPE)
  set(raw)
  if(NOT type STREQUAL "INTERFACE_LIBRARY")
    get_target_property(direct ${target} LINK_LIBRARIES)
    if(direct)
      list(APPEND raw ${direct})
    endif()
  endif()
  get_target_property(interface ${target} INTERFACE_LINK_LIBRARIES)
  if(interface)
    list(APPEND raw ${interface})
  endif()
  set(links)
  foreach(item IN LISTS raw)
    string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" item "${item}")
    if(NOT TARGET "${item}")
      continue()
    endif()
    get_target_property(aliased "${item}" ALIASED_TARGET)
    if(aliased)
      set(item "${aliased}")
    endif()
    if(item IN_LIST project_targets)
      list(APPEND links "${item}")
    endif()
  endforeach()
  list(REMOVE_DUPLICATES links)
  set(${out} ${links} PARENT_SCOPE)
endfunction()

# facecap_check_layers(ORDER...): at the end of the top-level CMakeLists.txt, once every target
# exists. Writes the graph to build/facecap-layer-graph.cmake (the check's own test reads it) and
# fails the configure step on the first wrong-way link, naming both ends.
function(facecap_check_layers)
  facecap_targets_below(targets "${CMAKE_SOURCE_DIR}")
  set(graph_text "set(FACECAP_LAYER_ORDER ${ARGN})\nset(real_TARGETS ${targets})\n")
  foreach(target IN LISTS targets)
    facecap_project_links(real_LINKS_${target} ${target} "${targets}")
    string(APPEND graph_text "set(real_LINKS_${target} ${real_LINKS_${target}})\n")
  endforeach()
  set(real_TARGETS ${targets})
  file(WRITE "${CMAKE_BINARY_DIR}/facecap-layer-graph.cmake" "${graph_text}")
  facecap_layer_violations(violations real ${ARGN})
  if(violations)
    list(GET violations 0 first)
    string(REPLACE ";" " " floors "${ARGN};${FACECAP_TOP_FLOOR}")
    message(FATAL_ERROR "layer check: ${first}: a target may link only layers before its own (${floors}); "
                        "see docs/architecture.md")
  endif()
endfunction()
