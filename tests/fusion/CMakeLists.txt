# fusion: the standard wireframe (the shipped asset, its derivation) and texture normalisation.
facecap_test(fusion_wireframe_test
  SOURCES wireframe_test.cpp
  DEPENDS facecap::fusion nlohmann_json::nlohmann_json
  LABELS quick)
add_dependencies(fusion_wireframe_test facecap_derive_wireframe)
target_compile_definitions(fusion_wireframe_test PRIVATE
  FACECAP_DERIVE_WIREFRAME="$<TARGET_FILE:facecap_derive_wireframe>"
  FACECAP_SOURCE_ASSETS_DIR="${CMAKE_SOURCE_DIR}/assets")

