# The head-scan test model (real LeePerrySmith scan + synthetic wrinkles at known places) is
# shared by the blend tests and the benchmarks.
add_library(facecap_head_model STATIC head_model.cpp blend_checks.cpp)
target_include_directories(facecap_head_model PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(facecap_head_model PUBLIC facecap::blend facecap_test_support opencv_imgproc)
target_compile_options(facecap_head_model PRIVATE ${FACECAP_WARNINGS})

facecap_test(blend_test
  SOURCES expressions_test.cpp geometry_test.cpp mesh_test.cpp model_io_test.cpp texture_rules_test.cpp wrinkle_test.cpp render_test.cpp blend_cli_test.cpp
  DEPENDS facecap::blend facecap_head_model nlohmann_json::nlohmann_json
  LABELS quick)
add_dependencies(blend_test facecap)
if(FACECAP_AVX2_KERNEL)
  target_compile_definitions(blend_test PRIVATE FACECAP_HAVE_AVX2_KERNEL)
endif()

# The blending core on the virtual rig's ground-truth model (sim/truth_model.h).
facecap_test(blend_truth_test
  SOURCES truth_model_test.cpp
  DEPENDS facecap::blend facecap::sim facecap_head_model nlohmann_json::nlohmann_json
  LABELS slow)
add_dependencies(blend_truth_test facecap)
facecap_test(blend_turntable_test
  SOURCES turntable_test.cpp
  DEPENDS facecap::blend
  LABELS quick)
