facecap_test(core_test
  SOURCES camera_model_test.cpp cpu_features_test.cpp rigid3_test.cpp rig_file_test.cpp image_io_test.cpp error_progress_test.cpp assets_test.cpp image_size_test.cpp parallel_tasks_test.cpp
  DEPENDS facecap::core Ceres::ceres
  LABELS quick)
