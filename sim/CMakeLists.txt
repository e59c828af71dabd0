# sim: the virtual rig (sim://rig), a backend like any other that also writes ground truth.
# It comes last: it renders boards (calib), subjects (blend's names) and writes sessions (capture),
# and no production code path links it; only the executable and the tests do.
facecap_layer(sim
  SOURCES
    src/lens.cpp
    src/mesh.cpp
    src/raster.cpp
    src/rig_model.cpp
    src/scene.cpp
    src/sensor.cpp
    src/subject.cpp
  DEPENDS
    facecap::core
    facecap::devices
    facecap::calib
    facecap::blend
    facecap::fusion
    facecap::capture
    opencv_imgproc
  PRIVATE_DEPENDS
    TinyGLTF::TinyGLTF
)
