# fusion: landmarks, photo-range registration, wireframe fitting, texture normalisation, wrinkle
# regions, writing base-face models. The only layer besides structured_light_pcl that links PCL.
facecap_layer(fusion
  SOURCES
    src/line_traces.cpp
    src/ridge_map.cpp
    src/wrinkle_regions.cpp
  DEPENDS
    facecap::core
    facecap::devices
    facecap::calib
    facecap::blend
    opencv_core
    opencv_imgproc
  PRIVATE_DEPENDS
    opencv_ximgproc
)
