// The take recorder: one code path records a take from the virtual rig's devices (sim://rig) and
// from a recorded session (replay://), commits only whole takes, and calls its hooks in order.
#include <gtest/gtest.h>

#include "facecap/capture/session.h"
#include "facecap/capture/take_recorder.h"
#include "facecap/core/error.h"
#include "facecap/core/image_io.h"
#include "facecap/devices/backend.h"
#include "facecap/devices/hardware.h"
#include "facecap/sim/backend.h"
#include "facecap/structured_light/replay.h"
#include "facecap/structured_light/scan_frames.h"
#include "test_support.h"

namespace facecap::capture {
namespace {
namespace fs = std::filesystem;
namespace sl = structured_light;

// A plane, small frames and OpenCV's 42-frame layout keep a take to a second or so.
const std::string kSimUri = "sim://rig?size=160x128&seed=7&target=plane";

struct Rig {
  std::unique_ptr<devices::Camera> photo;
  devices::RangeFinderDevices range;
  TakeDevices take_devices() const { return {photo.get(), range.camera.get(), range.projector.get()}; }
};

Rig open_sim_rig() { return {devices::open_camera(kSimUri), devices::open_range_finder(kSimUri)}; }

// A take's folder as the replay backends open it: the photo as a plain folder of frames, the
// scan as a raw scan folder.
Rig open_replay_rig(const fs::path& take) {
  return {devices::open_camera("replay://" + take.string()), sl::open_scan_range_finder("replay://" + (take / "scan").string())};
}

sl::PatternSequence small_sequence() { return sl::opencv_graycode_layout(1024, 768); }

void expect_same_pixels(const cv::Mat& a, const cv::Mat& b, const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  ASSERT_EQ(a.type(), b.type()) << what;
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0) << what;
}

class TakeRecorderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    devices::register_hardware_backends();
    sim::register_sim_backend();
  }
};

TEST_F(TakeRecorderTest, SimRigAndReplayRecordTheSameTakeThroughOneCodePath) {
  test::ScratchDir live("take_recorder_live"), replayed("take_recorder_replayed");
  {
    SessionWriter writer(live.path(), "s", {"neutral", "brow_raise"});
    const Rig rig = open_sim_rig();
    TakeRecorder recorder(writer, rig.take_devices(), small_sequence());
    const TakeSummary t = recorder.record("neutral");
    EXPECT_EQ(t.index, 0);
    EXPECT_EQ(t.photo_size, cv::Size(160, 128));
    EXPECT_EQ(t.scan_size, cv::Size(160, 128));
    EXPECT_EQ(t.scan_frames, 42);
    EXPECT_EQ(recorder.remaining(), std::vector<std::string>{"brow_raise"});
  }
  EXPECT_TRUE(verify_session(live.path()).empty());
  const fs::path live_take = live.path() / "takes" / "neutral";

  // The recorded take, replayed through the same recorder into another session.
  {
    SessionWriter writer(replayed.path(), "s", {"neutral"});
    const Rig rig = open_replay_rig(live_take);
    TakeRecorder recorder(writer, rig.take_devices(), sl::read_scan_frames(live_take / "scan").sequence);
    recorder.record("neutral");
  }
  EXPECT_TRUE(verify_session(replayed.path()).empty());
  const fs::path replayed_take = replayed.path() / "takes" / "neutral";
  expect_same_pixels(read_image(live_take / "photo.png"), read_image(replayed_take / "photo.png"), "photo");
  const sl::ScanFrames a = sl::read_scan_frames(live_take / "scan"), b = sl::read_scan_frames(replayed_take / "scan");
  ASSERT_EQ(a.images.size(), b.images.size());
  for (std::size_t i = 0; i < a.images.size(); ++i) expect_same_pixels(a.images[i], b.images[i], "frame " + std::to_string(i));
}

// Records what the recorder tells its hooks, and can fail at one of them.
class LoggingHooks : public TakeHooks {
 public:
  std::vector<std::string> calls;
  bool fail_before_scan = false;
  const SessionWriter* writer = nullptr;
  void before_photo(const std::string& take, int index) override { calls.push_back("photo " + take + " " + std::to_string(index)); }
  void before_scan(const std::string& take, int index) override {
    calls.push_back("scan " + take + " " + std::to_string(index));
    if (fail_before_scan) throw Error(ErrorKind::disconnected, "test", "the range finder went away");
  }
  void after_commit(const std::string& take, int index, const fs::path& dir) override {
    calls.push_back("commit " + take + " " + std::to_string(index));
    EXPECT_NE(writer->manifest().find(take), nullptr) << "after_commit runs once the take is committed";
    EXPECT_TRUE(fs::exists(dir / "photo.png"));
  }
};

TEST_F(TakeRecorderTest, HooksRunAtTheTakesInstantsAndAFailureCommitsNothing) {
  test::ScratchDir dir("take_recorder_hooks");
  SessionWriter writer(dir.path(), "s", {"neutral", "brow_raise"});
  const Rig rig = open_sim_rig();
  LoggingHooks hooks;
  hooks.writer = &writer;
  TakeRecorder recorder(writer, rig.take_devices(), small_sequence(), {}, &hooks);
  recorder.record("brow_raise");
  EXPECT_EQ(hooks.calls, (std::vector<std::string>{"photo brow_raise 1", "scan brow_raise 1", "commit brow_raise 1"}));

  hooks.fail_before_scan = true;
  try {
    recorder.record("neutral");
    FAIL() << "the hook's failure must end the take";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::disconnected);
  }
  EXPECT_EQ(read_session(dir.path()).find("neutral"), nullptr);
  EXPECT_NE(read_session(dir.path()).find("brow_raise"), nullptr);
  EXPECT_TRUE(verify_session(dir.path()).empty());
  // The failed take is recorded again from scratch: its leftover photo does not survive into it.
  hooks.fail_before_scan = false;
  recorder.record("neutral");
  EXPECT_TRUE(verify_session(dir.path()).empty());
  EXPECT_TRUE(recorder.remaining().empty());
}

TEST_F(TakeRecorderTest, MisuseIsRefusedWithTheRightKind) {
  test::ScratchDir dir("take_recorder_misuse");
  SessionWriter writer(dir.path(), "s", {"neutral"});
  const Rig rig = open_sim_rig();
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
  EXPECT_EQ(kind_of([&] { TakeRecorder(writer, rig.take_devices(), sl::opencv_graycode_layout(640, 480)); }),
            ErrorKind::inconsistent);
  TakeRecorder recorder(writer, rig.take_devices(), small_sequence());
  EXPECT_EQ(kind_of([&] { recorder.record("brow_raise"); }), ErrorKind::usage);
  recorder.record("neutral");
  EXPECT_EQ(kind_of([&] { recorder.record("neutral"); }), ErrorKind::inconsistent);
  EXPECT_TRUE(verify_session(dir.path()).empty());
}

}  // namespace
}  // namespace facecap::capture
