# Every SIMD kernel's level builds keep to their own namespace (core/cpu_features.h says why: a
# symbol two levels' files both define is one to the linker, which keeps either copy for every
# caller, so AVX-512 code could run on a CPU without it).
#   cmake -DNM=nm "-DARCHIVES=a.a|b.a" -P tests/cmake/simd_symbols_test.cmake
# In each archive, every member built by facecap_simd_kernel() (NAME.LEVEL.cpp.o) must define no
# symbol the linker sees outside that level's namespace simd_LEVEL.
cmake_minimum_required(VERSION 3.25)
string(REPLACE "|" ";" ARCHIVES "${ARCHIVES}")
if(NOT ARCHIVES)
  message(FATAL_ERROR "simd symbols test: no ARCHIVES given")
endif()
set(members 0)
set(failures 0)
foreach(archive IN LISTS ARCHIVES)
  execute_process(COMMAND "${NM}" -A -C --defined-only "${archive}"
    OUTPUT_VARIABLE listing RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "simd symbols test: ${NM} ${archive}: ${err}")
  endif()
  string(REPLACE "\n" ";" lines "${listing}")
  set(seen)
  foreach(line IN LISTS lines)
    # archive:member: [address] TYPE name; lower-case types other than weak ones are local, and
    # 'u' is unique data (an inline variable: the same constant in every level's file).
    if(NOT line MATCHES "^[^:]*:([^:]+)\\.(baseline|avx2|avx512)\\.cpp\\.o: *[0-9a-f]* ([A-Za-z]) (.*)$")
      continue()
    endif()
    set(member "${CMAKE_MATCH_1}.${CMAKE_MATCH_2}")
    set(level "${CMAKE_MATCH_2}")
    set(type "${CMAKE_MATCH_3}")
    set(symbol "${CMAKE_MATCH_4}")
    list(APPEND seen "${member}")
    if(type MATCHES "^[a-hj-z]$" AND NOT type STREQUAL "v" AND NOT type STREQUAL "w")
      continue()
    endif()
    # Data the toolchain adds rather than the kernel's code: AddressSanitizer's one-definition-rule
    # indicators (one per instrumented global, whose own symbol is checked) and the exception
    # unwinder's reference to the C++ personality routine (the same in every file).
    if(symbol MATCHES "^(__odr_asan|DW\\.ref\\.)")
      continue()
    endif()
    string(FIND "${symbol}" "simd_${level}::" at)
    if(at EQUAL -1)
      message(SEND_ERROR "${archive}: ${member} defines '${symbol}' (${type}) outside simd_${level}")
      math(EXPR failures "${failures} + 1")
    endif()
  endforeach()
  list(REMOVE_DUPLICATES seen)
  list(LENGTH seen n)
  if(n EQUAL 0)
    message(SEND_ERROR "${archive}: no member built by facecap_simd_kernel()")
    math(EXPR failures "${failures} + 1")
  endif()
  math(EXPR members "${members} + ${n}")
endforeach()
if(failures GREATER 0)
  message(FATAL_ERROR "simd symbols test: ${failures} problem(s)")
endif()
message(STATUS "simd symbols test: ${members} level builds, each within its namespace")
