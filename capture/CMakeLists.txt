# capture: capture plans, sessions on disk, takes, QA, the operator's flow.
facecap_layer(capture
  SOURCES
    src/photo_and_scan.cpp
    src/plan.cpp
    src/session.cpp
    src/take_recorder.cpp
  DEPENDS
    facecap::core
    facecap::devices
    facecap::structured_light
  PRIVATE_DEPENDS
    facecap::blend
    nlohmann_json::nlohmann_json
    OpenSSL::Crypto
)
