// The take recorder: one code path records a take from the virtual rig's devices (sim://rig) and
// from a recorded session (replay://), commits only whole takes, and calls its hooks in order.
#include <gtest/gtest.h>

#include "facecap/session/session.h"
#include "facecap/session/session_store.h"
#include "facecap/capture/take_recorder.h"
#include "facecap/core/error.h"
#include "recorder_rigs.h"
#include "session_fixtures.h"
#include "test_support.h"

namespace facecap::capture {
namespace {
namespace fs = std::filesystem;
namespace sl = structured_light;
using namespace facecap::session;
using rigs::RecorderRig;

// A plane and small frames (and small_sequence()) keep a take to a second or so.
const std::string kSimUri = "sim://rig?size=160x128&seed=7&target=plane";

RecorderRig open_sim_rig() { return rigs::open_sim_rig(kSimUri); }

using rigs::small_sequence;

class TakeRecorderTest : public rigs::RecorderTest {};

TEST_F(TakeRecorderTest, SimRigAndReplayRecordTheSameTakeThroughOneCodePath) {
  test::ScratchDir live("take_recorder_live"), replayed("take_recorder_replayed");
  {
    SessionStore writer(live.path(), fixtures::start_of({"neutral", "brow_raise"}));
    const RecorderRig rig = open_sim_rig();
    TakeRecorder recorder(writer, rig.devices(), small_sequence());
    const CaptureSummary t = recorder.record("neutral");
    EXPECT_EQ(t.index, 0);
    EXPECT_EQ(t.photo_size, cv::Size(160, 128));
    EXPECT_EQ(t.scan_size, cv::Size(160, 128));
    EXPECT_EQ(t.scan_frames, 42);
    EXPECT_EQ(recorder.remaining(), std::vector<std::string>{"brow_raise"});
  }
  EXPECT_TRUE(verify_session(live.path()).empty());
  const fs::path live_take = live.path() / "takes" / "neutral" / "attempt-1";

  // The recorded take, replayed through the same recorder into another session.
  {
    SessionStore writer(replayed.path(), fixtures::start_of({"neutral"}));
    const RecorderRig rig = rigs::open_replay_rig(live_take, "scan");
    TakeRecorder recorder(writer, rig.devices(), sl::read_scan_frames(live_take / "scan").sequence);
    recorder.record("neutral");
  }
  EXPECT_TRUE(verify_session(replayed.path()).empty());
  rigs::expect_same_recording(live_take, replayed.path() / "takes" / "neutral" / "attempt-1", "scan");
}

TEST_F(TakeRecorderTest, HooksRunAtTheTakesInstantsAndAFailureCommitsNothing) {
  test::ScratchDir dir("take_recorder_hooks");
  SessionStore writer(dir.path(), fixtures::start_of({"neutral", "brow_raise"}));
  const RecorderRig rig = open_sim_rig();
  rigs::LoggingHooks hooks([&](const std::string& take) { return writer.session().counted(take) != nullptr; });
  TakeRecorder recorder(writer, rig.devices(), small_sequence(), {}, &hooks);
  recorder.record("brow_raise");
  EXPECT_EQ(hooks.calls, (std::vector<std::string>{"attempt brow_raise 1 1", "photo brow_raise 1", "scan brow_raise 1", "commit brow_raise 1"}));

  hooks.fail_before_scan = true;
  try {
    recorder.record("neutral");
    FAIL() << "the hook's failure must end the take";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::disconnected);
  }
  const Session after_failure = read_session(dir.path());
  EXPECT_EQ(after_failure.counted("neutral"), nullptr);
  ASSERT_EQ(after_failure.take("neutral")->attempts.size(), 1u);  // journalled as failed, with why
  EXPECT_EQ(after_failure.take("neutral")->attempts[0].status, AttemptStatus::failed);
  EXPECT_NE(after_failure.take("neutral")->attempts[0].failure.find("the range finder went away"), std::string::npos)
      << after_failure.take("neutral")->attempts[0].failure;
  EXPECT_NE(after_failure.counted("brow_raise"), nullptr);
  EXPECT_TRUE(verify_session(dir.path()).empty());
  // The take is recorded again as attempt 2, from scratch: the failed one's photo is gone.
  hooks.fail_before_scan = false;
  recorder.record("neutral");
  EXPECT_EQ(read_session(dir.path()).counted("neutral")->number, 2);
  EXPECT_FALSE(fs::exists(dir.path() / "takes/neutral/attempt-1"));
  EXPECT_TRUE(verify_session(dir.path()).empty());
  EXPECT_TRUE(recorder.remaining().empty());
}

TEST_F(TakeRecorderTest, MisuseIsRefusedWithTheRightKind) {
  test::ScratchDir dir("take_recorder_misuse");
  SessionStore writer(dir.path(), fixtures::start_of({"neutral"}, "s", 2));
  const RecorderRig rig = open_sim_rig();
  auto kind_of = [](const std::function<void()>& f) {
    try {
      f();
    } catch (const Error& e) {
      return e.kind();
    }
    return ErrorKind::internal;  // "no error": never what these expect
  };
  EXPECT_EQ(kind_of([&] { TakeRecorder(writer, {rig.photo.get(), nullptr, rig.range.projector.get()}, small_sequence()); }),
            ErrorKind::usage);
  EXPECT_EQ(kind_of([&] { TakeRecorder(writer, rig.devices(), sl::opencv_graycode_layout(640, 480)); }),
            ErrorKind::inconsistent);
  TakeRecorder recorder(writer, rig.devices(), small_sequence());
  EXPECT_EQ(kind_of([&] { recorder.record("brow_raise"); }), ErrorKind::usage);
  // A retake keeps the first attempt; past the plan's max_attempts (2 here) it is refused.
  recorder.record("neutral");
  recorder.record("neutral");
  EXPECT_EQ(kind_of([&] { recorder.record("neutral"); }), ErrorKind::inconsistent);
  EXPECT_EQ(read_session(dir.path()).take("neutral")->committed_count(), 2);
  EXPECT_TRUE(verify_session(dir.path()).empty());
}

// The QA measure sees the attempt's files before the commit; its figures are journalled with the
// attempt and returned whatever they are (the verdict is the flow's), and a measure that throws
// fails the attempt as a device would. Without a measure the figures stay empty.
TEST_F(TakeRecorderTest, QaFiguresAreMeasuredBeforeTheCommitAndJournalled) {
  test::ScratchDir dir("take_recorder_qa");
  SessionStore writer(dir.path(), fixtures::start_of({"neutral", "brow_raise"}, "s", 2));
  const RecorderRig rig = open_sim_rig();
  TakeRecorder recorder(writer, rig.devices(), small_sequence());
  EXPECT_TRUE(recorder.record("brow_raise").qa.empty());

  std::vector<std::string> seen;
  recorder.set_qa_measure([&](const fs::path& attempt_dir, const std::string& take) {
    EXPECT_TRUE(fs::exists(attempt_dir / "photo.png"));
    EXPECT_TRUE(fs::exists(attempt_dir / "scan" / "sequence.json"));
    EXPECT_EQ(attempt_dir.parent_path().filename(), ".incoming") << "measured after the commit";
    seen.push_back(take);
    if (seen.size() == 2) throw Error(ErrorKind::malformed, "photo.png", "cannot be measured");
    return std::map<std::string, double>{{"face_sharpness", 3.5}, {"face_found", 1}};
  });
  const CaptureSummary measured = recorder.record("neutral");
  EXPECT_EQ(measured.qa, (std::map<std::string, double>{{"face_sharpness", 3.5}, {"face_found", 1}}));
  EXPECT_EQ(read_session(dir.path()).counted("neutral")->qa, measured.qa);
  EXPECT_TRUE(read_session(dir.path()).counted("brow_raise")->qa.empty());

  EXPECT_EQ(test::thrown_kind([&] { recorder.record("neutral"); }), ErrorKind::malformed);
  const Session after = read_session(dir.path());
  ASSERT_EQ(after.take("neutral")->attempts.size(), 2u);
  EXPECT_EQ(after.take("neutral")->attempts[1].status, AttemptStatus::failed);
  EXPECT_EQ(after.counted("neutral")->number, 1);
  EXPECT_EQ(seen, (std::vector<std::string>{"neutral", "neutral"}));
  EXPECT_TRUE(verify_session(dir.path()).empty());
}

}  // namespace
}  // namespace facecap::capture
