# capture: capture plans, sessions on disk, takes, QA, the operator's flow.
facecap_interface_layer(capture
  DEPENDS
    facecap::core
    facecap::devices
    facecap::calib
    facecap::blend
    facecap::fusion
)
