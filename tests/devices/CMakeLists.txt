facecap_test(devices_test
  SOURCES uri_registry_test.cpp paired_range_finder_test.cpp
  DEPENDS facecap::devices
  LABELS quick)

# A test that talks GigE Vision over 127.0.0.1: slow, and one at a time, since every camera on the
# loopback answers on the one GVCP port.
function(facecap_gige_loopback_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;DEPENDS" ${ARGN})
  facecap_test(${name} SOURCES ${ARG_SOURCES} DEPENDS ${ARG_DEPENDS} LABELS slow TIMEOUT ${ARG_TIMEOUT}
    RESOURCE_LOCK gige_loopback)
endfunction()

# Against Aravis's own fake GigE Vision camera (aravis-tools).
facecap_gige_loopback_test(devices_aravis_gige_test
  SOURCES aravis_gige_test.cpp
  DEPENDS facecap::devices nlohmann_json::nlohmann_json
  TIMEOUT 120)
target_compile_definitions(devices_aravis_gige_test PRIVATE FACECAP_ARV_FAKE_GV_CAMERA="${ARV_FAKE_GV_CAMERA}")
add_dependencies(devices_aravis_gige_test facecap)

facecap_test(devices_aravis_fake_test
  SOURCES aravis_fake_interface_test.cpp
  DEPENDS facecap::devices
  LABELS quick)

# The Camera base's state machine over the sim, replay and Aravis fake-interface backends.
facecap_test(devices_camera_state_test
  SOURCES camera_state_test.cpp
  DEPENDS facecap::devices facecap::sim
  LABELS quick)

facecap_test(devices_pixel_convert_test
  SOURCES pixel_convert_test.cpp
  DEPENDS facecap::devices opencv_imgcodecs
  LABELS quick)

facecap_test(devices_recording_test
  SOURCES recording_replay_test.cpp
  DEPENDS facecap::devices nlohmann_json::nlohmann_json
  LABELS quick)
add_dependencies(devices_recording_test facecap)

facecap_test(devices_v4l2_test
  SOURCES v4l2_test.cpp
  DEPENDS facecap::devices
  LABELS quick)

facecap_test(devices_libcamera_test
  SOURCES libcamera_test.cpp
  DEPENDS facecap::devices
  LABELS quick)

facecap_gige_loopback_test(devices_fake_gige_server_test
  SOURCES fake_gige_server_test.cpp
  DEPENDS facecap::devices nlohmann_json::nlohmann_json
  TIMEOUT 120)
target_compile_definitions(devices_fake_gige_server_test PRIVATE FACECAP_TEST_BUILD_DIR="${CMAKE_BINARY_DIR}")
add_dependencies(devices_fake_gige_server_test facecap facecap-fake-gige)

facecap_test(devices_cli_test
  SOURCES devices_cli_test.cpp
  DEPENDS facecap::core nlohmann_json::nlohmann_json
  LABELS quick)
add_dependencies(devices_cli_test facecap)

# The virtual rig served over GigE Vision (sim/gige_source.h) and scanned through aravis://.
facecap_gige_loopback_test(devices_sim_gige_test
  SOURCES sim_gige_test.cpp
  DEPENDS facecap::devices facecap::sim facecap::structured_light
  TIMEOUT 180)
