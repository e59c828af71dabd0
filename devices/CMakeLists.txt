# devices: the Camera, Projector and range-finder interfaces, device URIs and the backend registry;
# backends (aravis, v4l2, libcamera, replay) and structured light live in their own folders here.
facecap_layer(devices
  SOURCES
    src/backend.cpp
    src/uri.cpp
  DEPENDS
    facecap::core
    opencv_imgproc
)

# Structured light (issue 5): patterns, decoding, triangulation, range scans.
add_subdirectory(structured_light)
