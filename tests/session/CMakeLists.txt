facecap_test(session_plan_test
  SOURCES plan_test.cpp
  DEPENDS facecap::session facecap::blend
  LABELS quick)
facecap_test(session_test
  SOURCES session_test.cpp
  DEPENDS facecap::session
  LABELS quick)
facecap_test(session_cli_test
  SOURCES session_cli_test.cpp
  DEPENDS facecap::session
  LABELS quick)

# The crash tests' capture: a session recorded through the store in a loop, killed and resumed by
# session_crash_test.
add_executable(session_crash_driver session_crash_driver.cpp)
target_link_libraries(session_crash_driver PRIVATE facecap::session)
target_compile_options(session_crash_driver PRIVATE ${FACECAP_WARNINGS})
set_target_properties(session_crash_driver PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/tests")
facecap_test(session_crash_test
  SOURCES session_crash_test.cpp
  DEPENDS facecap::session
  LABELS slow)
target_compile_definitions(session_crash_test PRIVATE
  FACECAP_CRASH_DRIVER="$<TARGET_FILE:session_crash_driver>")
add_dependencies(session_crash_test session_crash_driver)
