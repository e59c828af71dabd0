# devices: the Camera, Projector and range-finder interfaces, device URIs and the backend registry;
# each backend lives in its own folder (aravis/, v4l2/, libcamera/, replay/), pixel conversions
# shared by the hardware backends in convert/ (and their inverse, for servers that act as a camera).
facecap_layer(devices
  SOURCES
    src/camera.cpp
    src/frame.cpp
    src/hardware.cpp
    src/paired_range_finder.cpp
    src/registry.cpp
    src/uri.cpp
    convert/pixel_convert.cpp
    convert/pixel_encode.cpp
    aravis/aravis_backend.cpp
    aravis/fake_gige_server.cpp
    v4l2/v4l2_backend.cpp
    libcamera/libcamera_backend.cpp
    replay/recording_writer.cpp
    replay/replay_backend.cpp
  DEPENDS
    facecap::core
    opencv_imgproc
    opencv_imgcodecs
    nlohmann_json::nlohmann_json
  PRIVATE_DEPENDS
    PkgConfig::ARAVIS
    PkgConfig::LIBV4L2
    PkgConfig::LIBCAMERA
    spdlog::spdlog
)

# A test server: a folder of PNG frames served as a GigE Vision camera (aravis/tools/).
add_executable(facecap-fake-gige aravis/tools/fake_gige_main.cpp)
target_link_libraries(facecap-fake-gige PRIVATE facecap::devices CLI11::CLI11)
target_compile_options(facecap-fake-gige PRIVATE ${FACECAP_WARNINGS})
# Structured light (its own layer, docs/architecture.md): patterns, decoding, triangulation, range scans.
add_subdirectory(structured_light)
