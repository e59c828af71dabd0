# fusion: the standard wireframe (the shipped asset, its derivation) and texture normalisation.
facecap_test(fusion_wireframe_test
  SOURCES wireframe_test.cpp
  DEPENDS facecap::fusion nlohmann_json::nlohmann_json
  LABELS quick)
add_dependencies(fusion_wireframe_test facecap_derive_wireframe)
target_compile_definitions(fusion_wireframe_test PRIVATE
  FACECAP_DERIVE_WIREFRAME="$<TARGET_FILE:facecap_derive_wireframe>"
  FACECAP_SOURCE_ASSETS_DIR="${CMAKE_SOURCE_DIR}/assets")

# Baking photos rendered by blend's preview renderer from a known texture back into the layout.
facecap_test(fusion_texture_test
  SOURCES texture_bake_test.cpp texture_fill_test.cpp
  DEPENDS facecap::fusion opencv_imgproc
  LABELS quick)
