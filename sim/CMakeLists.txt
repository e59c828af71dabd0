# sim: the virtual rig (sim://rig), a backend like any other that also writes ground truth.
# It comes last: it renders boards (calib), subjects (blend's names) and writes sessions (capture),
# and no production code path links it; only the executable and the tests do.
facecap_layer(sim
  SOURCES
    src/backend.cpp
    src/gige_source.cpp
    src/lens.cpp
    src/mesh.cpp
    src/raster.cpp
    src/rig_model.cpp
    src/scene.cpp
    src/sensor.cpp
    src/subject.cpp
    src/truth_model.cpp
    src/virtual_rig.cpp
  DEPENDS
    facecap::core
    facecap::devices
    facecap::calib
    facecap::blend
    facecap::fusion
    facecap::capture
    facecap::structured_light
    opencv_imgproc
  PRIVATE_DEPENDS
    opencv_ximgproc
    nlohmann_json::nlohmann_json
)
# Where the virtual subject's head scan and landmark template are read from by default.
target_compile_definitions(facecap_sim PRIVATE FACECAP_SIM_SHARED_DATA="${FACECAP_SHARED_DATA}")
