# calib: boards, detection, camera and projector intrinsics, rig extrinsics, reports.
facecap_layer(calib
  SOURCES
    src/board_file.cpp
    src/board_geometry.cpp
    src/board_render.cpp
    src/tag_detector.cpp
  DEPENDS
    facecap::core
    facecap::devices
    opencv_core
    opencv_imgproc
    opencv_aruco
    PkgConfig::APRILTAG
  PRIVATE_DEPENDS
    PkgConfig::CAIRO
)
