# The layer check's own test, on the real tree's link graph (cmake/FacecapLayerCheck.cmake writes it
# to build/facecap-layer-graph.cmake at configure time):
#   cmake -DGRAPH=build/facecap-layer-graph.cmake -P tests/cmake/layer_check_test.cmake
# The graph as configured must pass; the graph plus one wrong-way link, from each floor to each floor
# after it (so into and out of every layer), must fail naming that link; the same link the right way
# round must pass.
cmake_minimum_required(VERSION 3.25)
include("${CMAKE_CURRENT_LIST_DIR}/../../cmake/FacecapLayerCheck.cmake")
if(NOT EXISTS "${GRAPH}")
  message(FATAL_ERROR "layer check test: ${GRAPH}: no such graph (configure the tree first)")
endif()
include("${GRAPH}")

set(failures 0)

facecap_layer_violations(violations real ${FACECAP_LAYER_ORDER})
if(violations)
  message(SEND_ERROR "the tree as configured: expected no wrong-way link, the check found: ${violations}")
  math(EXPR failures "${failures} + 1")
endif()

# One library per floor (the sub-library structured_light_pcl, and the top floor's two kinds of
# library, besides); each must be a real target so the test follows the tree.
set(representatives)
foreach(layer IN LISTS FACECAP_LAYER_ORDER)
  list(APPEND representatives facecap_${layer})
endforeach()
list(APPEND representatives facecap_structured_light_pcl facecap_cli facecap_test_support)
foreach(target IN LISTS representatives)
  if(NOT target IN_LIST real_TARGETS)
    message(FATAL_ERROR "layer check test: ${target} is not a target of the configured tree")
  endif()
endforeach()

# The floors docs/architecture.md gives these targets: a sub-library is on its layer's floor, and
# what is not a layer's library is on the top floor.
foreach(pair facecap_structured_light:structured_light facecap_structured_light_pcl:structured_light
             facecap_fusion:fusion facecap_cli:app facecap_test_support:app facecap_test_support_blend:app facecap:app)
  string(REPLACE ":" ";" pair "${pair}")
  list(GET pair 0 target)
  list(GET pair 1 expected_layer)
  facecap_layer_of(layer ${target} ${FACECAP_LAYER_ORDER})
  if(NOT layer STREQUAL expected_layer)
    message(SEND_ERROR "${target}: expected on the floor of ${expected_layer}, the check puts it on ${layer}")
    math(EXPR failures "${failures} + 1")
  endif()
endforeach()

# Sets OUT to the violations of the real graph with one more link FROM -> TO (the function's scope
# keeps the change to itself).
function(violations_with_link out from to)
  list(APPEND real_LINKS_${from} ${to})
  facecap_layer_violations(found real ${FACECAP_LAYER_ORDER})
  set(${out} "${found}" PARENT_SCOPE)
endfunction()

set(checked 0)
foreach(low IN LISTS representatives)
  facecap_floor_of(low_layer low_floor ${low} ${FACECAP_LAYER_ORDER})
  foreach(high IN LISTS representatives)
    facecap_floor_of(high_layer high_floor ${high} ${FACECAP_LAYER_ORDER})
    if(NOT low_floor LESS high_floor)
      continue()
    endif()
    violations_with_link(wrong_way ${low} ${high})
    set(expected "${low} (layer ${low_layer}) links ${high} (layer ${high_layer})")
    if(NOT wrong_way STREQUAL expected)
      message(SEND_ERROR "link ${low} -> ${high}: expected exactly \"${expected}\", the check found \"${wrong_way}\"")
      math(EXPR failures "${failures} + 1")
    endif()
    violations_with_link(right_way ${high} ${low})
    if(right_way)
      message(SEND_ERROR "link ${high} -> ${low} goes down the floors, but the check found \"${right_way}\"")
      math(EXPR failures "${failures} + 1")
    endif()
    math(EXPR checked "${checked} + 1")
  endforeach()
endforeach()

if(failures GREATER 0)
  message(FATAL_ERROR "layer check test: ${failures} failure(s) in ${checked} pairs of floors")
endif()
message(STATUS "layer check test: ${checked} wrong-way links found, each named; the tree itself passes")
