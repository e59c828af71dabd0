// sim://rig seeds each take attempt's frames by (seed, take, attempt) (sim/staging.h): frames
// grabbed between takes, as a live preview grabs them, change no byte of the takes, while another
// attempt of the same take draws noise of its own. At 160x128, so that it stays quick.
#include <gtest/gtest.h>

#include <chrono>

#include "capture_support.h"
#include "facecap/capture/take_recorder.h"
#include "facecap/session/plan.h"
#include "facecap/session/session_store.h"
#include "facecap/sim/capture_rig.h"

namespace facecap::capture {
namespace {
namespace fs = std::filesystem;

// Records neutral, brow_raise and a second attempt of brow_raise; `preview` runs between them.
void record_session(const fs::path& dir, const std::function<void(const RigDevices&)>& preview) {
  sim::SimCaptureRig rig("sim://rig?size=160x128", dir / "ground_truth");
  session::SessionStore store(dir, test::quick_session_start());
  TakeRecorder recorder(store, rig.devices(), rig.sequence(), {}, &rig.take_hooks());
  recorder.record("neutral");
  preview(rig.devices());
  recorder.record("brow_raise");
  preview(rig.devices());
  recorder.record("brow_raise");
}

TEST(PreviewSeeding, FramesGrabbedBetweenTakesChangeNoByteOfTheTakes) {
  test::ScratchDir plain("preview_seeding_plain"), previewed("preview_seeding_previewed");
  record_session(plain.path(), [](const RigDevices&) {});
  int grabbed = 0;
  record_session(previewed.path(), [&](const RigDevices& d) {
    for (int i = 0; i < 3; ++i, ++grabbed) d.photo->capture(std::chrono::milliseconds(3000));
    for (int i = 0; i < 5; ++i, ++grabbed) d.range_camera->capture(std::chrono::milliseconds(3000));
  });
  EXPECT_EQ(grabbed, 16);
  test::expect_same_take_files(plain.path(), previewed.path());

  // The retake is the same face and pose under other noise: its photo differs from the first's.
  const fs::path take = plain.path() / "takes" / "brow_raise";
  EXPECT_NE(read_file(take / "attempt-1" / "photo.png"), read_file(take / "attempt-2" / "photo.png"));
}

}  // namespace
}  // namespace facecap::capture
