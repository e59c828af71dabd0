# fusion: landmarks, photo-range registration, wireframe fitting, texture normalisation, writing
# base-face models. The only layer that links PCL.
facecap_layer(fusion
  SOURCES
    src/face_box.cpp
    src/landmark_drawing.cpp
    src/landmark_files.cpp
    src/landmark_net.cpp
    src/landmark_refine.cpp
    src/landmarks.cpp
    src/net_layers.cpp
    src/tfjs_weights.cpp
  DEPENDS
    facecap::core
    facecap::devices
    facecap::calib
    facecap::blend
    Eigen3::Eigen
    opencv_core
    opencv_imgproc
    opencv_objdetect
  PRIVATE_DEPENDS
    nlohmann_json::nlohmann_json
)
