# sim: the virtual rig (sim://rig), a backend like any other that also writes ground truth.
# It comes last: it renders boards (calib), subjects (blend's names) and writes sessions (capture),
# and no production code path links it; only the executable and the tests do.
facecap_interface_layer(sim
  DEPENDS
    facecap::core
    facecap::devices
    facecap::calib
    facecap::blend
    facecap::fusion
    facecap::capture
)
