#include <gtest/gtest.h>

#include "facecap/core/error.h"
#include "facecap/core/progress.h"

#include <mutex>
#include <thread>
#include <vector>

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
  EXPECT_EQ(exit_code_for(ErrorKind::cancelled), 130);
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

// A sink that keeps every event, as a console would receive them.
class RecordingSink : public ProgressSink {
 public:
  void on_progress(const ProgressEvent& e) noexcept override {
    std::lock_guard lock(mutex);
    events.push_back({e.type, *e.label, e.done, e.total, e.job});
  }
  struct Seen {
    ProgressEvent::Type type;
    std::string label;
    std::size_t done, total;
    std::uint64_t job;
  };
  std::mutex mutex;
  std::vector<Seen> events;
};

TEST(Progress, SinkReceivesStartStepsAndFinish) {
  set_progress_style(ProgressStyle::lines);  // the terminal must stay silent under a scope
  testing::internal::CaptureStderr();
  RecordingSink sink;
  {
    ProgressScope scope(sink);
    Progress p("poses", 3);
    p.step();
    p.step(2);
    p.done();
    p.done();  // once only
  }
  Progress outside("outside", 1);  // after the scope: the terminal again, not the sink
  outside.done();
  const std::string terminal = testing::internal::GetCapturedStderr();
  set_progress_style(ProgressStyle::none);
  ASSERT_EQ(sink.events.size(), 4u);
  EXPECT_EQ(sink.events[0].type, ProgressEvent::Type::started);
  EXPECT_EQ(sink.events[1].type, ProgressEvent::Type::stepped);
  EXPECT_EQ(sink.events[1].done, 1u);
  EXPECT_EQ(sink.events[2].done, 3u);
  EXPECT_EQ(sink.events[3].type, ProgressEvent::Type::finished);
  for (const auto& e : sink.events) {
    EXPECT_EQ(e.label, "poses");
    EXPECT_EQ(e.total, 3u);
    EXPECT_EQ(e.job, sink.events[0].job);
  }
  EXPECT_EQ(terminal.find("poses"), std::string::npos) << terminal;
  EXPECT_NE(terminal.find("outside: 0/1 done"), std::string::npos) << terminal;
}

TEST(Progress, StepsFromWorkerThreadsReachTheCreatorsSink) {
  RecordingSink sink;
  ProgressScope scope(sink);
  Progress p("tiles", 40);
  std::vector<std::thread> workers;
  for (int t = 0; t < 4; ++t)
    workers.emplace_back([&p] {
      for (int i = 0; i < 10; ++i) p.step();
    });
  for (auto& w : workers) w.join();
  p.done();
  std::size_t steps = 0, most = 0;
  for (const auto& e : sink.events)
    if (e.type == ProgressEvent::Type::stepped) ++steps, most = std::max(most, e.done);
  EXPECT_EQ(steps, 40u);
  EXPECT_EQ(most, 40u);
  EXPECT_EQ(sink.events.back().type, ProgressEvent::Type::finished);
}

TEST(Progress, CancelEndsTheJobAtItsNextStepWithKindCancelled) {
  RecordingSink sink;
  CancelToken cancel;
  ProgressScope scope(sink, &cancel);
  Progress p("session takes", 10);
  int steps_run = 0;
  try {
    for (int i = 0; i < 10; ++i) {
      p.step();
      ++steps_run;
      if (i == 2) cancel.cancel();  // as a console's stop button would, between two steps
    }
    FAIL() << "the job ran to the end despite the cancel";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::cancelled);
    EXPECT_EQ(e.subject(), "session takes");
  }
  EXPECT_EQ(steps_run, 3);
  EXPECT_EQ(exit_code_for(ErrorKind::cancelled), 130);
}

TEST(Progress, UncancelledTokenLetsTheJobRun) {
  RecordingSink sink;
  CancelToken cancel;
  ProgressScope scope(sink, &cancel);
  Progress p("work", 5);
  EXPECT_NO_THROW(p.step(5));
  EXPECT_FALSE(cancel.cancelled());
}

}  // namespace
}  // namespace facecap
