# fusion: photo-range registration, wireframe fitting, texture normalisation, writing base-face
# models. The only layer that links PCL (through structured_light_pcl, privately: PCL's headers stay
# out of the public ones).
facecap_layer(fusion
  SOURCES
    src/take_capture.cpp
    src/photo_scan_motion.cpp
    src/feature_motion.cpp
    src/photometric_alignment.cpp
    src/rigid_areas.cpp
    src/scan_mesh.cpp
    src/aligned_depth.cpp
    src/scan_alignment.cpp
    src/registration.cpp
  DEPENDS
    facecap::core
    facecap::devices
    facecap::structured_light
    facecap::calib
    facecap::blend
    Eigen3::Eigen
    opencv_core
  PRIVATE_DEPENDS
    facecap::structured_light_pcl
    ${PCL_REGISTRATION_LIBRARIES}
    ${PCL_KDTREE_LIBRARIES}
    opencv_imgproc
    opencv_features2d
    opencv_calib3d
)
# PCL's ICP header instantiates Eigen's umeyama() for 3xN float matrices, where GCC 12 sees an SSE
# load of a 3-vector as "partly outside array bounds" (a false positive: Eigen pads its unaligned
# loads); only that file is spared the warning.
set_source_files_properties(src/scan_alignment.cpp PROPERTIES COMPILE_OPTIONS "-Wno-array-bounds")
