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
    src/texture_kernel_baseline.cpp
    src/weights.cpp
    src/wrinkle.cpp
    src/wrinkles.cpp
    src/sheet.cpp
    src/render/gbuffer.cpp
    src/turntable.cpp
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

# The texture kernel's AVX2 + FMA build, chosen at run time on CPUs that have it (texture_kernel.h).
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag("-mavx2 -mfma" FACECAP_COMPILER_HAS_AVX2)
if(FACECAP_COMPILER_HAS_AVX2 AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  target_sources(facecap_blend PRIVATE src/texture_kernel_avx2.cpp)
  set_source_files_properties(src/texture_kernel_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")
  set_source_files_properties(src/texture_kernel_baseline.cpp PROPERTIES COMPILE_DEFINITIONS FACECAP_HAVE_AVX2_KERNEL)
  set(FACECAP_AVX2_KERNEL ON CACHE INTERNAL "blend has an AVX2 texture kernel")
else()
  set(FACECAP_AVX2_KERNEL OFF CACHE INTERNAL "blend has an AVX2 texture kernel")
endif()
