// The calibration recorder: one code path records a board pose from the virtual rig's devices
// (sim://rig) and from recorded captures (replay://), writes the layout calib reads, commits only
// whole poses, resumes, and refuses misuse with the documented kinds.
#include <gtest/gtest.h>

#include "facecap/calib/captures.h"
#include "facecap/capture/calibration_recorder.h"
#include "facecap/core/error.h"
#include "facecap/core/file_io.h"
#include "facecap/sim/virtual_rig.h"
#include "facecap/sim/world.h"
#include "recorder_rigs.h"
#include "test_support.h"

namespace facecap::capture {
namespace {
namespace fs = std::filesystem;
namespace sl = structured_light;
using rigs::RecorderRig;

// The board at the first calibration pose and small frames (and small_sequence()) keep a pose to
// a second or so.
const std::string kSimUri = "sim://rig?size=160x128&seed=7&target=board";

RecorderRig open_sim_rig() { return rigs::open_sim_rig(kSimUri); }

using rigs::small_sequence;
calib::BoardSpec board() { return sim::SimOptions().board; }

// The mean of a scan's white frame: what the range camera's exposure scales.
double white_level(const fs::path& range_dir) {
  const sl::ScanFrames scan = sl::read_scan_frames(range_dir);
  return cv::mean(scan.images.at(std::size_t(scan.sequence.find(sl::PatternKind::white))))[0];
}

class CalibrationRecorderTest : public rigs::RecorderTest {};

TEST_F(CalibrationRecorderTest, SimRigAndReplayRecordTheSamePoseThroughOneCodePath) {
  test::ScratchDir live("calibration_recorder_live"), replayed("calibration_recorder_replayed");
  {
    CalibrationCapturesWriter writer(live.path(), board());
    const RecorderRig rig = open_sim_rig();
    CalibrationRecorder recorder(writer, rig.devices(), small_sequence());
    const CaptureSummary p = recorder.record(3);
    EXPECT_EQ(p.name, "003");
    EXPECT_EQ(p.index, 3);
    EXPECT_EQ(p.photo_size, cv::Size(160, 128));
    EXPECT_EQ(p.scan_size, cv::Size(160, 128));
    EXPECT_EQ(p.scan_frames, 42);
    EXPECT_EQ(writer.poses(), std::vector<std::string>{"003"});
  }
  // What calib reads: the manifest names the board and the pose, whose files are there.
  const calib::Captures captures = calib::read_captures(live.path());
  ASSERT_EQ(captures.poses.size(), 1u);
  EXPECT_EQ(captures.poses[0].name, "003");
  EXPECT_EQ(read_file(captures.board_file, 1u << 20), calib::format_board(board()));
  const fs::path live_pose = live.path() / "poses" / "003";

  // The recorded pose, replayed through the same recorder into other captures.
  {
    CalibrationCapturesWriter writer(replayed.path(), board());
    const RecorderRig rig = rigs::open_replay_rig(live_pose, "range");
    CalibrationRecorder recorder(writer, rig.devices(), sl::read_scan_frames(live_pose / "range").sequence);
    recorder.record(3);
  }
  for (const char* file : {"manifest.json", "board.yaml"})
    EXPECT_EQ(read_file(live.path() / file, 1u << 20), read_file(replayed.path() / file, 1u << 20)) << file;
  rigs::expect_same_recording(live_pose, replayed.path() / "poses" / "003", "range");
}

TEST_F(CalibrationRecorderTest, TheRangeExposureIsSetOnTheRangeCamera) {
  test::ScratchDir dir("calibration_recorder_exposure");
  CalibrationCapturesWriter writer(dir.path(), board());
  const RecorderRig rig = open_sim_rig();
  CalibrationRecorder as_is(writer, rig.devices(), small_sequence());
  as_is.record(0);
  PhotoAndScanOptions options;
  options.range_exposure_us = 0.5 * sim::kSimCameraExposureUs;
  CalibrationRecorder lowered(writer, rig.devices(), small_sequence(), options);
  lowered.record(1);
  // Half the exposure collects half the light, plus the noise, offset and rounding of the sensor
  // on each side; the white board fills a good part of the frame, so its mean falls well below
  // 0.75 of the full exposure's and stays above a quarter of it.
  const double full = white_level(dir.path() / "poses" / "000" / "range");
  const double half = white_level(dir.path() / "poses" / "001" / "range");
  EXPECT_GT(full, 20.0) << "the board must be lit for the comparison to say anything";
  EXPECT_LT(half, 0.75 * full);
  EXPECT_GT(half, 0.25 * full);
}

TEST_F(CalibrationRecorderTest, HooksRunAtThePosesInstantsAndAFailureCommitsNothing) {
  test::ScratchDir dir("calibration_recorder_hooks");
  CalibrationCapturesWriter writer(dir.path(), board());
  const RecorderRig rig = open_sim_rig();
  rigs::LoggingHooks hooks([&](const std::string& pose) { return writer.committed(pose); });
  CalibrationRecorder recorder(writer, rig.devices(), small_sequence(), {}, &hooks);
  recorder.record(1);
  EXPECT_EQ(hooks.calls, (std::vector<std::string>{"attempt 001 1 1", "photo 001 1", "scan 001 1", "commit 001 1"}));

  hooks.fail_before_scan = true;
  EXPECT_EQ(test::thrown_kind([&] { recorder.record(0); }), ErrorKind::disconnected);
  EXPECT_FALSE(writer.committed("000"));
  EXPECT_EQ(calib::read_captures(dir.path()).poses.size(), 1u) << "the manifest lists the committed pose only";
  // The failed pose is recorded again from scratch: its leftover photo does not survive into it.
  hooks.fail_before_scan = false;
  recorder.record(0);
  EXPECT_EQ(writer.poses(), (std::vector<std::string>{"000", "001"}));
  EXPECT_EQ(calib::read_captures(dir.path()).poses.size(), 2u);
}

TEST_F(CalibrationRecorderTest, AWriterResumesTheCommittedPosesOfItsBoard) {
  test::ScratchDir dir("calibration_recorder_resume");
  const RecorderRig rig = open_sim_rig();
  {
    CalibrationCapturesWriter writer(dir.path(), board());
    CalibrationRecorder(writer, rig.devices(), small_sequence()).record(2);
  }
  CalibrationCapturesWriter resumed(dir.path(), board());
  EXPECT_EQ(resumed.poses(), std::vector<std::string>{"002"});
  CalibrationRecorder recorder(resumed, rig.devices(), small_sequence());
  EXPECT_EQ(test::thrown_kind([&] { recorder.record(2); }), ErrorKind::inconsistent);
  recorder.record(0);
  EXPECT_EQ(resumed.poses(), (std::vector<std::string>{"000", "002"}));

  calib::BoardSpec another = board();
  another.squares_x += 2;
  EXPECT_EQ(test::thrown_kind([&] { CalibrationCapturesWriter(dir.path(), another); }), ErrorKind::inconsistent);
  fs::remove_all(dir.path() / "poses" / "000" / "range");
  EXPECT_EQ(test::thrown_kind([&] { CalibrationCapturesWriter(dir.path(), board()); }), ErrorKind::file_not_found)
      << "a listed pose whose files are gone is not resumed over";
}

TEST_F(CalibrationRecorderTest, MisuseIsRefusedWithTheRightKind) {
  test::ScratchDir dir("calibration_recorder_misuse");
  CalibrationCapturesWriter writer(dir.path(), board());
  const RecorderRig rig = open_sim_rig();
  EXPECT_EQ(test::thrown_kind([&] {
              CalibrationRecorder(writer, {rig.photo.get(), rig.range.camera.get(), nullptr}, small_sequence());
            }),
            ErrorKind::usage);
  EXPECT_EQ(test::thrown_kind([&] { CalibrationRecorder(writer, rig.devices(), sl::opencv_graycode_layout(640, 480)); }),
            ErrorKind::inconsistent);
  PhotoAndScanOptions bad;
  bad.range_exposure_us = 0;
  EXPECT_EQ(test::thrown_kind([&] { CalibrationRecorder(writer, rig.devices(), small_sequence(), bad); }),
            ErrorKind::usage);
  CalibrationRecorder recorder(writer, rig.devices(), small_sequence());
  EXPECT_EQ(test::thrown_kind([&] { recorder.record(-1); }), ErrorKind::usage);
  EXPECT_EQ(test::thrown_kind([&] { recorder.record(1000); }), ErrorKind::usage);
  EXPECT_EQ(test::thrown_kind([&] { writer.commit_pose("004"); }), ErrorKind::file_not_found)
      << "a pose is committed only once its files are written";
  recorder.record(4);
  EXPECT_EQ(test::thrown_kind([&] { recorder.record(4); }), ErrorKind::inconsistent);
  EXPECT_EQ(test::thrown_kind([&] { writer.commit_pose("004"); }), ErrorKind::inconsistent);
  EXPECT_EQ(writer.poses(), std::vector<std::string>{"004"});
}

}  // namespace
}  // namespace facecap::capture
