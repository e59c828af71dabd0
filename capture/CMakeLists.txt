# capture: capture plans, sessions on disk, takes, QA, the operator's flow.
facecap_layer(capture
  SOURCES
    src/session.cpp
  DEPENDS
    facecap::core
    facecap::devices
  PRIVATE_DEPENDS
    nlohmann_json::nlohmann_json
    OpenSSL::Crypto
)
