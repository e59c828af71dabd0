// Speech tracks are checked for time order (phone_track.h) and WAVE files round-trip (audio.h).
#include <gtest/gtest.h>

#include <cmath>

#include "facecap/core/error.h"
#include "facecap/core/file_io.h"
#include "facecap/lipsync/audio.h"
#include "facecap/lipsync/phone_track.h"
#include "test_support.h"

namespace facecap::lipsync {
namespace {

PhoneTrack track_of(std::vector<TimedUnit> units, double duration) {
  PhoneTrack t;
  t.units = std::move(units);
  t.duration_s = duration;
  t.source = "test.json";
  return t;
}

TEST(PhoneTrack, OrderedUnitsPassAndTimesGoingBackwardsNameTheUnit) {
  EXPECT_NO_THROW(validate_track(track_of({{0, 0.1, "SIL", 1}, {0.1, 0.2, "P", 2}, {0.2, 0.4, "AA1", 3}}, 0.4)));
  try {
    validate_track(track_of({{0, 0.3, "SIL", 1}, {0.2, 0.4, "P", 2}}, 0.4));
    FAIL() << "overlapping units passed";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::malformed);
    EXPECT_NE(std::string(e.what()).find("unit 2 ('P')"), std::string::npos) << e.what();
  }
  EXPECT_THROW(validate_track(track_of({{0.5, 0.4, "P", 1}}, 1)), Error);
  EXPECT_THROW(validate_track(track_of({{0, NAN, "P", 1}}, 1)), Error);
  EXPECT_THROW(validate_track(track_of({{0, 2, "P", 1}}, 1)), Error);
}

TEST(Audio, WaveRoundTripsAndWhatIsNotAudioIsRefused) {
  test::ScratchDir dir("lipsync_audio");
  Audio a{16000, {}};
  for (int i = 0; i < 1600; ++i) a.samples.push_back(std::int16_t(8000 * std::sin(i * 0.1)));
  write_wav(dir / "tone.wav", a);
  const Audio back = read_wav(dir / "tone.wav");
  EXPECT_EQ(back.sample_rate, 16000);
  EXPECT_EQ(back.samples, a.samples);
  EXPECT_DOUBLE_EQ(back.duration_s(), 0.1);
  write_file_atomic(dir / "text.wav", "hello, this is not a sound");
  try {
    read_wav(dir / "text.wav");
    FAIL() << "a text file was read as audio";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::malformed);
    EXPECT_NE(std::string(e.what()).find("is not audio"), std::string::npos) << e.what();
  }
}

// The real speech clips of ../shared/data are 16-bit mono PCM.
TEST(Audio, ReadsTheRealSpeechClip) {
  const std::string clip = "phoneme/pocketsphinx-librivox-align/sense_and_sensibility_01_austen_64kb-0870.wav";
  FACECAP_SKIP_WITHOUT_SHARED_DATA(clip);
  const Audio a = read_wav(test::shared_data() / clip);
  EXPECT_GT(a.sample_rate, 7999);
  EXPECT_GT(a.duration_s(), 1.0);
}

}  // namespace
}  // namespace facecap::lipsync
