# Fusion's wrinkle finder on the virtual rig's ground-truth model, whose true wrinkle lines grade it.
facecap_test(fusion_wrinkle_test
  SOURCES wrinkle_regions_test.cpp
  DEPENDS facecap::fusion facecap_test_support_blend
  LABELS quick)
