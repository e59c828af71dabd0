# fusion: photo-range registration, wireframe fitting, texture normalisation, writing base-face
# models. The only layer that links PCL.
facecap_interface_layer(fusion
  DEPENDS
    facecap::core
    facecap::devices
    facecap::calib
    facecap::blend
)
