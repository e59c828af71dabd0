# fusion: the standard wireframe (the shipped asset, its derivation), texture normalisation and the
# wrinkle finder.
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

# The wrinkle finder on the virtual rig's ground-truth model, whose true wrinkle lines grade it.
facecap_test(fusion_wrinkle_test
  SOURCES wrinkle_regions_test.cpp
  DEPENDS facecap::fusion facecap_test_support_blend
  LABELS quick)

# The wireframe fitting on the virtual rig at 640x512 (three takes rendered once per process),
# graded against the rig's in-process ground truth. Landmarks come from the truth in every test
# (named so); the range surface is the true one in the UpperBound tests and the decoded scan in
# the RealScan one.
facecap_test(fusion_fitting_sim_test
  SOURCES fitting_sim_test.cpp mesh_closest_point.cpp
  DEPENDS facecap::fusion facecap::sim facecap::structured_light
  LABELS slow)

# The fitting's inputs and failures on small synthetic data.
facecap_test(fusion_fitting_test
  SOURCES fitting_inputs_test.cpp
  DEPENDS facecap::fusion
  LABELS quick)
