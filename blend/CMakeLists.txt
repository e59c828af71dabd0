# blend: the base-face model format and the blending core (geometry, texture rules, wrinkle
# templates, visemes over time, preview rendering).
facecap_layer(blend
  SOURCES
    src/expressions.cpp
    src/geometry.cpp
    src/gltf.cpp
    src/mesh.cpp
    src/model.cpp
    src/texture.cpp
    src/weights.cpp
    src/wrinkle.cpp
    src/wrinkles.cpp
    src/sheet.cpp
    src/render/rasterizer.cpp
  DEPENDS
    facecap::core
    Eigen3::Eigen
    opencv_core
    opencv_imgproc
    opencv_imgcodecs
  PRIVATE_DEPENDS
    nlohmann_json::nlohmann_json
    TinyGLTF::TinyGLTF
)
