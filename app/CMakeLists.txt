# The facecap executable: argument parsing and wiring only.
add_library(facecap_cli STATIC
  cli.cpp
  commands/blend.cpp
  commands/board.cpp
  commands/build.cpp
  commands/calib.cpp
  commands/decode.cpp
  commands/demo.cpp
  commands/devices.cpp
  commands/landmarks.cpp
  commands/rig.cpp
  commands/session.cpp
  commands/scan.cpp
  commands/sim.cpp
)
target_link_libraries(facecap_cli PUBLIC
  facecap::core
  facecap::devices
  facecap::structured_light
  facecap::calib
  facecap::blend
  facecap::fusion
  facecap::capture
  facecap::sim
  CLI11::CLI11
  nlohmann_json::nlohmann_json
  opencv_core
)
target_compile_definitions(facecap_cli PRIVATE FACECAP_VERSION="${PROJECT_VERSION}")
target_compile_options(facecap_cli PRIVATE ${FACECAP_WARNINGS})

add_executable(facecap main.cpp)
target_link_libraries(facecap PRIVATE facecap_cli)
target_compile_options(facecap PRIVATE ${FACECAP_WARNINGS})

# facecap speak (commands/speak.cpp) calls the lip-sync parts that land beside it; until they do it
# is compiled here against their declarations (commands/speak_pending.h) and linked nowhere. At the
# merge it moves into facecap_cli above and speak_pending.h goes.
add_library(facecap_speak_pending OBJECT commands/speak.cpp)
target_link_libraries(facecap_speak_pending PRIVATE facecap::lipsync facecap::blend CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_options(facecap_speak_pending PRIVATE ${FACECAP_WARNINGS})
