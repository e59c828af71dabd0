# sim: the virtual rig (sim://rig), a backend like any other that also writes ground truth.
# It comes last: it renders boards (calib), subjects (blend's names) and writes sessions (capture),
# and no production code path links it; only the executable and the tests do.
facecap_layer(sim
  SOURCES
    src/backend.cpp
    src/capture_rig.cpp
    src/contact_sheet.cpp
    src/gige_source.cpp
    src/ground_truth.cpp
    src/lens.cpp
    src/raster.cpp
    src/recordings.cpp
    src/rig_model.cpp
    src/scene.cpp
    src/sensor.cpp
    src/sim_devices.cpp
    src/skin_tone.cpp
    src/staging.cpp
    src/subject.cpp
    src/subject_files.cpp
    src/truth_model.cpp
    src/virtual_rig.cpp
    src/world.cpp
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
