# session: capture plans and the crash-safe session store on disk, read by fusion's build and
# written by capture's recorders.

# The shipped plans are compiled in, so that fixtures/plans/ holds the one copy of each and the
# program needs no file beside it (plan.h). Editing a plan re-runs the configure step.
set(facecap_plan_dir "${PROJECT_SOURCE_DIR}/fixtures/plans")
foreach(plan default japanese_visemes quick)
  file(READ "${facecap_plan_dir}/${plan}.yaml" FACECAP_PLAN_${plan})
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${facecap_plan_dir}/${plan}.yaml")
endforeach()
configure_file(src/builtin_plans.cpp.in "${CMAKE_CURRENT_BINARY_DIR}/builtin_plans.cpp" @ONLY)

facecap_layer(session
  SOURCES
    "${CMAKE_CURRENT_BINARY_DIR}/builtin_plans.cpp"
    src/durable_files.cpp
    src/file_digest.cpp
    src/path_names.cpp
    src/plan.cpp
    src/session.cpp
    src/session_layout.cpp
    src/session_journal.cpp
    src/session_store.cpp
  DEPENDS
    facecap::core
    nlohmann_json::nlohmann_json
  PRIVATE_DEPENDS
    facecap::blend
    OpenSSL::Crypto
    yaml-cpp
)
target_include_directories(facecap_session PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/src")
