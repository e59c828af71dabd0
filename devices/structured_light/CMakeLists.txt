# structured_light: pattern sequences, the raw scan folder, decoding, triangulation and range
# scans of the projector + camera range finder.
add_library(facecap_structured_light STATIC
  src/acquire.cpp
  src/consistency.cpp
  src/decode.cpp
  src/dlpc350.cpp
  src/exposure_control.cpp
  src/projector_backends.cpp
  src/replay.cpp
  src/scan_frames.cpp
  src/scanner.cpp
  src/sequence.cpp
  src/triangulate.cpp
  src/x11_projector.cpp
)
add_library(facecap::structured_light ALIAS facecap_structured_light)
target_include_directories(facecap_structured_light PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include")
target_link_libraries(facecap_structured_light
  PUBLIC facecap::devices facecap::core opencv_core
  PRIVATE opencv_imgproc nlohmann_json::nlohmann_json PkgConfig::X11 PkgConfig::LIBUSB)
target_compile_options(facecap_structured_light PRIVATE ${FACECAP_WARNINGS})
set_target_properties(facecap_structured_light PROPERTIES POSITION_INDEPENDENT_CODE ON)
# The decoder's pixel loops are written for the auto-vectoriser: -O3 lets it use its full cost model,
# and -fno-trapping-math lets it turn float selects into vector blends (nothing here reads FP traps).
set_source_files_properties(src/decode.cpp PROPERTIES COMPILE_OPTIONS "-O3;-fno-trapping-math")
# Its kernels, one version per instruction-set level (core/cpu_features.h), the same flags, and no
# contraction of a * b + c into FMA, which the wider levels have and the baseline has not: every
# version then rounds as the baseline does, and their outputs are bit-identical.
facecap_simd_kernel(facecap_structured_light src/decode_kernels.simd.cpp LEVELS baseline avx2 avx512
  OPTIONS -O3 -fno-trapping-math -ffp-contract=off)

# The scan as a PCL cloud, apart so that only code that wants PCL pays for its headers.
add_library(facecap_structured_light_pcl STATIC src/pcl_adapter.cpp)
add_library(facecap::structured_light_pcl ALIAS facecap_structured_light_pcl)
target_include_directories(facecap_structured_light_pcl PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include")
target_include_directories(facecap_structured_light_pcl SYSTEM PUBLIC ${PCL_INCLUDE_DIRS})
target_link_libraries(facecap_structured_light_pcl PUBLIC facecap::structured_light ${PCL_COMMON_LIBRARIES})
target_compile_options(facecap_structured_light_pcl PRIVATE ${FACECAP_WARNINGS})
