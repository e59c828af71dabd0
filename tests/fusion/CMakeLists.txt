# fusion/: photo-range registration. Ground-truth readers for grading (the virtual rig's head poses,
# landmarks and true surfaces) are a helper library of these tests.
add_library(facecap_fusion_test_truth STATIC registration_truth.cpp)
target_link_libraries(facecap_fusion_test_truth PUBLIC facecap::core facecap::blend PRIVATE nlohmann_json::nlohmann_json)
target_compile_options(facecap_fusion_test_truth PRIVATE ${FACECAP_WARNINGS})

facecap_test(fusion_registration_test
  SOURCES registration_test.cpp
  DEPENDS facecap::fusion facecap_fusion_test_truth opencv_imgproc
  LABELS slow)
facecap_test(fusion_registration_inputs_test
  SOURCES rigid_areas_test.cpp
  DEPENDS facecap::fusion
  LABELS quick)
facecap_test(fusion_registration_statue_test
  SOURCES statue_test.cpp
  DEPENDS facecap::fusion
  LABELS slow)
