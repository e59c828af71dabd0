# Tests of the configure step itself: the layer check (cmake/FacecapLayerCheck.cmake).

# Every wrong-way link between floors, on the configured tree's graph: a `cmake -P` run, seconds.
add_test(NAME layer_check.every_floor_pair
  COMMAND "${CMAKE_COMMAND}" "-DGRAPH=${CMAKE_BINARY_DIR}/facecap-layer-graph.cmake"
          -P "${CMAKE_CURRENT_SOURCE_DIR}/layer_check_test.cmake")
set_tests_properties(layer_check.every_floor_pair PROPERTIES LABELS quick)

# The check wired into real configures (about 15 s each): a PRIVATE link out of structured_light
# into calib, one out of fusion into capture (a later layer), and a layer linking the top floor.
foreach(link facecap_structured_light:facecap_calib facecap_fusion:facecap_capture facecap_sim:facecap_cli)
  string(REPLACE ":" "_to_" name "${link}")
  add_test(NAME layer_check.configure_${name}
    COMMAND "${CMAKE_COMMAND}" "-DSOURCE_DIR=${CMAKE_SOURCE_DIR}" "-DBINARY_DIR=${CMAKE_BINARY_DIR}/layer-check/${name}"
            "-DGENERATOR=${CMAKE_GENERATOR}" "-DLINK=${link}" -P "${CMAKE_CURRENT_SOURCE_DIR}/configure_with_link.cmake")
  set_tests_properties(layer_check.configure_${name} PROPERTIES LABELS slow TIMEOUT 300)
endforeach()

# Every SIMD kernel's level builds define symbols only in their level's namespace
# (cmake/FacecapSimd.cmake): nm over the libraries that have kernels, seconds.
get_property(simd_targets GLOBAL PROPERTY FACECAP_SIMD_KERNEL_TARGETS)
list(REMOVE_DUPLICATES simd_targets)
set(simd_archives)
foreach(target IN LISTS simd_targets)
  list(APPEND simd_archives "$<TARGET_FILE:${target}>")
endforeach()
string(REPLACE ";" "|" simd_archives "${simd_archives}")
add_test(NAME simd_kernels.symbols_within_their_level
  COMMAND "${CMAKE_COMMAND}" "-DNM=${CMAKE_NM}" "-DARCHIVES=${simd_archives}"
          -P "${CMAKE_CURRENT_SOURCE_DIR}/simd_symbols_test.cmake")
set_tests_properties(simd_kernels.symbols_within_their_level PROPERTIES LABELS quick)
