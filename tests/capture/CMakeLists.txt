facecap_test(capture_plan_test
  SOURCES plan_test.cpp
  DEPENDS facecap::capture facecap::blend
  LABELS quick)
facecap_test(capture_session_test
  SOURCES session_test.cpp
  DEPENDS facecap::capture
  LABELS quick)
facecap_test(capture_session_cli_test
  SOURCES session_cli_test.cpp
  DEPENDS facecap::capture
  LABELS quick)
facecap_test(capture_take_recorder_test
  SOURCES take_recorder_test.cpp
  DEPENDS facecap::capture facecap::sim
  LABELS quick)
facecap_test(capture_calibration_recorder_test
  SOURCES calibration_recorder_test.cpp
  DEPENDS facecap::capture facecap::sim
  LABELS quick)

# The crash tests' capture: a session recorded through the store in a loop, killed and resumed by
# capture_session_crash_test.
add_executable(capture_session_crash_driver session_crash_driver.cpp)
target_link_libraries(capture_session_crash_driver PRIVATE facecap::capture)
target_compile_options(capture_session_crash_driver PRIVATE ${FACECAP_WARNINGS})
set_target_properties(capture_session_crash_driver PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/tests")
facecap_test(capture_session_crash_test
  SOURCES session_crash_test.cpp
  DEPENDS facecap::capture
  LABELS slow)
target_compile_definitions(capture_session_crash_test PRIVATE
  FACECAP_CRASH_DRIVER="$<TARGET_FILE:capture_session_crash_driver>")
add_dependencies(capture_session_crash_test capture_session_crash_driver)
