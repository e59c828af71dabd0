facecap_test(capture_take_recorder_test
  SOURCES take_recorder_test.cpp
  DEPENDS facecap::capture facecap::sim
  LABELS quick)
# The take recorder's tests record into the store with the session tests' small plans.
target_include_directories(capture_take_recorder_test PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/../session")
facecap_test(capture_calibration_recorder_test
  SOURCES calibration_recorder_test.cpp
  DEPENDS facecap::capture facecap::sim
  LABELS quick)
facecap_test(capture_flow_test
  SOURCES capture_flow_test.cpp
  DEPENDS facecap::capture facecap::sim
  LABELS quick)
# QA per take and the rig's drift on one rendered session (facecap sim session, calib rig, sim
# calib): about 25 s on an idle machine, hence slow.
facecap_test(capture_take_qa_test
  SOURCES take_qa_test.cpp
  DEPENDS facecap::capture facecap::sim opencv_imgproc
  LABELS slow)
add_dependencies(capture_take_qa_test facecap)
# facecap capture end to end at 320x256: unattended, and keys typed in tmux's terminal.
facecap_test(capture_cli_test
  SOURCES capture_cli_test.cpp
  DEPENDS facecap::capture facecap::sim
  LABELS slow)
add_dependencies(capture_cli_test facecap)
# facecap capture with a BayerRG8 photo camera over GigE Vision on 127.0.0.1 (the virtual rig's
# still camera served by the fake GigE server): slow, and alone on the loopback's GVCP port.
facecap_test(capture_gige_colour_test
  SOURCES capture_gige_colour_test.cpp
  DEPENDS facecap::capture facecap::sim facecap::structured_light opencv_imgproc
  LABELS slow
  RESOURCE_LOCK gige_loopback
  TIMEOUT 300)
add_dependencies(capture_gige_colour_test facecap)
# facecap capture with both devices over GigE Vision: a BayerRG8 photo camera on 127.0.0.1, a range
# camera on 127.0.0.2 lit by an x11:// projector on Xvfb, inside a network namespace of the test's own.
facecap_test(capture_gige_rig_test
  SOURCES capture_gige_rig_test.cpp
  DEPENDS facecap::capture facecap::sim facecap::structured_light PkgConfig::X11
  LABELS slow
  RESOURCE_LOCK gige_loopback
  TIMEOUT 300)
add_dependencies(capture_gige_rig_test facecap)
