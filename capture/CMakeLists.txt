# capture: capture plans, sessions on disk, takes, QA, the operator's flow.

# The shipped plans are compiled in, so that fixtures/plans/ holds the one copy of each and the
# program needs no file beside it (plan.h). Editing a plan re-runs the configure step.
set(facecap_plan_dir "${PROJECT_SOURCE_DIR}/fixtures/plans")
foreach(plan default japanese_visemes quick)
  file(READ "${facecap_plan_dir}/${plan}.yaml" FACECAP_PLAN_${plan})
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${facecap_plan_dir}/${plan}.yaml")
endforeach()
configure_file(src/builtin_plans.cpp.in "${CMAKE_CURRENT_BINARY_DIR}/builtin_plans.cpp" @ONLY)

facecap_layer(capture
  SOURCES
    "${CMAKE_CURRENT_BINARY_DIR}/builtin_plans.cpp"
    src/calibration_captures.cpp
    src/calibration_recorder.cpp
    src/durable_files.cpp
    src/file_digest.cpp
    src/path_names.cpp
    src/photo_and_scan.cpp
    src/plan.cpp
    src/session.cpp
    src/session_layout.cpp
    src/session_journal.cpp
    src/session_store.cpp
    src/take_recorder.cpp
  DEPENDS
    facecap::core
    facecap::devices
    facecap::structured_light
    facecap::calib
    nlohmann_json::nlohmann_json
  PRIVATE_DEPENDS
    facecap::blend
    OpenSSL::Crypto
    yaml-cpp
)
target_include_directories(facecap_capture PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/src")
