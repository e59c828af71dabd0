# Proves the layer check is wired into the real configure step: configures the tree (without tests
# or benchmarks, to keep it short) with one wrong-way link added through
# FACECAP_LAYER_CHECK_EXTRA_LINK=FROM:TO, and expects the configure to fail naming FROM and TO.
#   cmake -DSOURCE_DIR=... -DBINARY_DIR=... -DGENERATOR=Ninja -DLINK=FROM:TO -P configure_with_link.cmake
cmake_minimum_required(VERSION 3.25)
string(REPLACE ":" ";" ends "${LINK}")
list(GET ends 0 from)
list(GET ends 1 to)
file(REMOVE_RECURSE "${BINARY_DIR}")
execute_process(
  COMMAND "${CMAKE_COMMAND}" -S "${SOURCE_DIR}" -B "${BINARY_DIR}" -G "${GENERATOR}"
          -DFACECAP_BUILD_TESTS=OFF -DFACECAP_BUILD_BENCHMARKS=OFF "-DFACECAP_LAYER_CHECK_EXTRA_LINK=${LINK}"
  RESULT_VARIABLE result
  OUTPUT_VARIABLE output
  ERROR_VARIABLE output)
file(REMOVE_RECURSE "${BINARY_DIR}")
# CMake wraps long messages: compare with the line breaks and indentation taken out.
string(REGEX REPLACE "[ \n]+" " " flat "${output}")
if(result EQUAL 0)
  message(FATAL_ERROR "configure with the link ${from} -> ${to} succeeded; the layer check should have failed it")
endif()
if(NOT flat MATCHES "layer check: ${from} \\(layer [a-z_]+\\) links ${to} \\(layer [a-z_]+\\)")
  message(FATAL_ERROR "configure with the link ${from} -> ${to} failed, but not naming that link:\n${output}")
endif()
message(STATUS "configure with the link ${from} -> ${to} failed, naming it")
