# fusion: landmarks, photo-range registration, wireframe fitting, texture normalisation, wrinkle
# regions, writing base-face models. The only layer besides structured_light_pcl that links PCL.
facecap_layer(fusion
  SOURCES
    src/colour_correction.cpp
    src/fitting.cpp
    src/initial_warp.cpp
    src/line_traces.cpp
    src/mesh_boundary.cpp
    src/mesh_laplacian.cpp
    src/photo_flow.cpp
    src/range_surface.cpp
    src/ridge_map.cpp
    src/texture_bake.cpp
    src/texture_fill.cpp
    src/thin_plate_spline.cpp
    src/wireframe.cpp
    src/wrinkle_regions.cpp
  DEPENDS
    facecap::core
    facecap::devices
    facecap::calib
    facecap::blend
    opencv_core
    opencv_imgproc
  PRIVATE_DEPENDS
    nlohmann_json::nlohmann_json
    opencv_video
    opencv_ximgproc
    Ceres::ceres
)

# The tool that derives the standard wireframe (assets/wireframe/) from MediaPipe's canonical face
# mesh: scripts/derive-wireframe.sh runs it. Built in the tree, not installed: the program reads
# the derived asset, never the source mesh.
add_executable(facecap_derive_wireframe
  tools/derive_wireframe.cpp
  tools/canonical_face_mesh.cpp
  tools/wireframe_opening.cpp
  tools/wireframe_regions.cpp
  tools/wireframe_preview.cpp)
target_link_libraries(facecap_derive_wireframe PRIVATE facecap::fusion CLI11::CLI11 nlohmann_json::nlohmann_json
                      opencv_imgcodecs)
target_compile_options(facecap_derive_wireframe PRIVATE ${FACECAP_WARNINGS})
