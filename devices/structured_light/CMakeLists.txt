# structured_light: pattern sequences, the raw scan folder, decoding, triangulation and range
# scans of the projector + camera range finder (issue 5).
add_library(facecap_structured_light STATIC
  src/decode.cpp
  src/scan_frames.cpp
  src/sequence.cpp
)
add_library(facecap::structured_light ALIAS facecap_structured_light)
target_include_directories(facecap_structured_light PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include")
target_link_libraries(facecap_structured_light
  PUBLIC facecap::devices facecap::core opencv_core
  PRIVATE opencv_imgproc nlohmann_json::nlohmann_json)
target_compile_options(facecap_structured_light PRIVATE ${FACECAP_WARNINGS})
set_target_properties(facecap_structured_light PROPERTIES POSITION_INDEPENDENT_CODE ON)
# The decoder's pixel loops are written for the auto-vectoriser: -O3 lets it use its full cost model,
# and -fno-trapping-math lets it turn float selects into vector blends (nothing here reads FP traps).
set_source_files_properties(src/decode.cpp PROPERTIES COMPILE_OPTIONS "-O3;-fno-trapping-math")
