#include <gtest/gtest.h>

#include "facecap/core/error.h"
#include "facecap/core/progress.h"

namespace facecap {
namespace {

TEST(Error, ExitCodesFollowTheContract) {
  EXPECT_EQ(exit_code_for(ErrorKind::check_failed), 1);
  EXPECT_EQ(exit_code_for(ErrorKind::usage), 2);
  for (auto k : {ErrorKind::file_not_found, ErrorKind::malformed, ErrorKind::unsupported_version, ErrorKind::inconsistent})
    EXPECT_EQ(exit_code_for(k), 3) << to_string(k);
  for (auto k : {ErrorKind::device_not_found, ErrorKind::device_busy, ErrorKind::timeout, ErrorKind::disconnected,
                 ErrorKind::unsupported_setting, ErrorKind::incomplete_frame})
    EXPECT_EQ(exit_code_for(k), 4) << to_string(k);
  EXPECT_EQ(exit_code_for(ErrorKind::internal), 70);
}

TEST(Error, KindNamesRoundTrip) {
  for (int k = 0; k <= static_cast<int>(ErrorKind::internal); ++k) {
    const auto kind = static_cast<ErrorKind>(k);
    EXPECT_EQ(error_kind_from_string(to_string(kind)), kind) << to_string(kind);
  }
  EXPECT_FALSE(error_kind_from_string("no_such_kind"));
}

TEST(Error, MessageIsOneLineLedBySubject) {
  const Error e(ErrorKind::malformed, "rig.yaml", "line one\nline two");
  EXPECT_STREQ(e.what(), "rig.yaml: line one line two");
  EXPECT_EQ(e.subject(), "rig.yaml");
}

TEST(Progress, BarShowsCountsAndEta) {
  const std::string half = Progress::render_bar("decode", 21, 42, 10.0, 10);
  EXPECT_EQ(half, "decode  21/42 [#####     ] ETA 10s");
  const std::string all = Progress::render_bar("decode", 42, 42, 75.0, 10);
  EXPECT_EQ(all, "decode  42/42 [##########] 1m15s");
}

TEST(Progress, SilentStyleCountsWithoutPrinting) {
  set_progress_style(ProgressStyle::none);
  testing::internal::CaptureStderr();
  {
    Progress p("work", 3);
    p.step();
    p.step(2);
  }
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
}

TEST(Progress, LineStylePrintsPlainLines) {
  set_progress_style(ProgressStyle::lines);
  testing::internal::CaptureStderr();
  {
    Progress p("work", 4);
    for (int i = 0; i < 4; ++i) p.step();
  }
  const std::string out = testing::internal::GetCapturedStderr();
  set_progress_style(ProgressStyle::none);
  EXPECT_NE(out.find("work: 1/4"), std::string::npos) << out;
  EXPECT_NE(out.find("work: 4/4 done"), std::string::npos) << out;
  EXPECT_EQ(out.find('\r'), std::string::npos) << "no carriage returns off a terminal";
}

}  // namespace
}  // namespace facecap
