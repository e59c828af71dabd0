// pair_range_finder (paired_range_finder.h): which pattern index a separate camera's frames get.
// A scripted camera stands in for the device: it delivers frames with the frame counters and
// damaged-frame counts a GigE camera would report.
#include <gtest/gtest.h>

#include <deque>

#include "accepting_camera.h"
#include "facecap/devices/paired_range_finder.h"

namespace facecap::devices {
namespace {

using namespace std::chrono_literals;

struct Script {
  std::deque<std::uint64_t> sequences;  // frame counters of the frames next_frame() returns
  std::uint64_t incomplete_before_first = 0;
  int triggers = 0;
};

class ScriptedCamera final : public test::AcceptingCamera {
 public:
  explicit ScriptedCamera(Script* script) : script_(script) {}
  CameraInfo info() const override { return {}; }
  StreamStats stream_stats() const override {
    StreamStats s;
    s.frames_incomplete = incomplete_;
    return s;
  }

 private:
  Frame next_frame_device(std::chrono::milliseconds) override {
    Frame f;
    f.meta.sequence = script_->sequences.front();
    script_->sequences.pop_front();
    // The damaged frames were seen before this good one arrived.
    incomplete_ = script_->incomplete_before_first;
    return f;
  }
  void trigger_software_device() override { ++script_->triggers; }

  Script* script_;
  std::uint64_t incomplete_ = 0;
};

class FixedProjector final : public Projector {
 public:
  ProjectorInfo info() const override { return {"test://projector", "test", 4, 4, {}}; }
  void show(const cv::Mat&, int index) override { index_ = index; }
  int current_pattern() const override { return index_; }
  void blank() override { index_ = -1; }

 private:
  int index_ = -1;
};

// The scripted camera paired with a fixed projector, streaming on software triggers.
RangeFinderDevices streaming_on_software_trigger(Script& script) {
  auto rf = pair_range_finder(std::make_unique<ScriptedCamera>(&script), std::make_unique<FixedProjector>());
  rf.camera->set_trigger(TriggerSource::software);
  rf.camera->start(2);
  return rf;
}

int shown_and_taken(RangeFinderDevices& rf, int index) {
  rf.projector->show(cv::Mat(), index);
  rf.camera->trigger_software();
  return rf.camera->next_frame(100ms).meta.pattern_index;
}

TEST(PairedRangeFinder, EachFrameCarriesThePatternLitAtItsTrigger) {
  Script script{{65534, 65535, 65536}, 0, 0};
  auto rf = streaming_on_software_trigger(script);
  EXPECT_EQ(shown_and_taken(rf, 4), 4);
  EXPECT_EQ(shown_and_taken(rf, 9), 9);
  EXPECT_EQ(shown_and_taken(rf, 2), 2);
  EXPECT_EQ(script.triggers, 3);
}

TEST(PairedRangeFinder, AFrameCounterThatSkipsGivesTheLaterTriggersPattern) {
  // The frame of the first trigger was damaged (counted, not delivered): the first good frame
  // answers the second trigger.
  Script script{{11}, 1, 0};
  auto rf = streaming_on_software_trigger(script);
  rf.projector->show(cv::Mat(), 5);
  rf.camera->trigger_software();
  rf.projector->show(cv::Mat(), 6);
  rf.camera->trigger_software();
  EXPECT_EQ(rf.camera->next_frame(100ms).meta.pattern_index, 6);
}

TEST(PairedRangeFinder, AFrameWithoutATriggerOrWithoutSoftwareTriggerCarriesNoPattern) {
  Script script{{1, 2, 3}, 0, 0};
  auto rf = streaming_on_software_trigger(script);
  EXPECT_EQ(shown_and_taken(rf, 1), 1);
  rf.projector->show(cv::Mat(), 2);
  EXPECT_EQ(rf.camera->next_frame(100ms).meta.pattern_index, -1);  // frame 2: nobody triggered it
  rf.camera->set_trigger(TriggerSource::free_run);
  EXPECT_EQ(rf.camera->next_frame(100ms).meta.pattern_index, -1);
  // The projector handle and the camera share the projector: either may go first.
  rf.projector.reset();
  rf.camera.reset();
}

}  // namespace
}  // namespace facecap::devices
