// GoogleTest main for every facecap test: a run in which every selected test was skipped (a test
// that needs hardware that is not there calls GTEST_SKIP) exits 77, which CTest reports as
// skipped (SKIP_RETURN_CODE 77) rather than passed.
#include <gtest/gtest.h>

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  const int rc = RUN_ALL_TESTS();
  const ::testing::UnitTest& ut = *::testing::UnitTest::GetInstance();
  if (rc == 0 && ut.test_to_run_count() > 0 && ut.skipped_test_count() == ut.test_to_run_count()) return 77;
  return rc;
}
