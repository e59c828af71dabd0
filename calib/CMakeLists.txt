# calib: boards, detection, camera and projector intrinsics, rig extrinsics, reports.
facecap_layer(calib
  SOURCES
    src/board_file.cpp
  DEPENDS
    facecap::core
    facecap::devices
)
