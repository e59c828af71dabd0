# core: the small shared base. Camera and lens models, rigid transforms, rig files, errors,
# image and file I/O, logging and progress, finding the shipped assets. Uses only Eigen, OpenCV core/imgcodecs and spdlog.
facecap_layer(core
  SOURCES
    src/assets.cpp
    src/camera_model.cpp
    src/cpu_features.cpp
    src/error.cpp
    src/file_io.cpp
    src/image_size.cpp
    src/image_io.cpp
    src/logging.cpp
    src/opencv_camera.cpp
    src/parallel_tasks.cpp
    src/progress.cpp
    src/rig_file.cpp
    src/rigid3.cpp
    src/yaml_file.cpp
  DEPENDS
    Eigen3::Eigen
    opencv_core
    opencv_imgcodecs
    spdlog::spdlog
    Threads::Threads
)
# Where asset_path() looks (core/assets.h): the install layout relative to the executable's folder,
# then this source tree's assets/ for an executable run from the build tree.
file(RELATIVE_PATH facecap_assets_from_bindir "/${CMAKE_INSTALL_BINDIR}" "/${FACECAP_INSTALL_ASSETSDIR}")
set_source_files_properties(src/assets.cpp PROPERTIES COMPILE_DEFINITIONS
  "FACECAP_ASSETS_FROM_BINDIR=\"${facecap_assets_from_bindir}\";FACECAP_SOURCE_ASSETS=\"${PROJECT_SOURCE_DIR}/assets\"")
