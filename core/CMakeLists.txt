# core: the small shared base. Camera and lens models, rigid transforms, rig files, errors,
# image and file I/O, logging and progress. Uses only Eigen, OpenCV core/imgcodecs and spdlog.
facecap_layer(core
  SOURCES
    src/camera_model.cpp
    src/error.cpp
    src/file_io.cpp
    src/image_size.cpp
    src/image_io.cpp
    src/logging.cpp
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
