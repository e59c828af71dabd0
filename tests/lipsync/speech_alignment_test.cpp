// pocketsphinx aligns speech into ARPAbet phones (speech_alignment.h): here on espeak-ng's own
// speech, whose phoneme events say where each phone is, and on bad input. The real clips are
// graded in speech_alignment_accuracy_test.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "facecap/core/error.h"
#include "facecap/lipsync/resample.h"
#include "facecap/lipsync/speech_alignment.h"
#include "facecap/lipsync/speech_synthesis.h"

namespace facecap::lipsync {
namespace {

std::vector<std::string> phones_of(const PhoneTrack& track) {
  std::vector<std::string> labels;
  for (const TimedUnit& u : track.units)
    if (u.label != "SIL") labels.push_back(u.label);
  return labels;
}

const TimedUnit* first_unit(const PhoneTrack& track, const std::string& label) {
  for (const TimedUnit& u : track.units)
    if (u.label == label) return &u;
  return nullptr;
}

// espeak-ng's 22.05 kHz speech, resampled to the model's 16 kHz: the transcript's phones come out
// in order, and where the synthesiser put them. Tolerance 60 ms: six of the aligner's 10 ms frames;
// a synthesiser's phoneme boundary and an acoustic model's need not agree closer (formant
// transitions straddle it).
TEST(SpeechAlignment, AlignsSynthesisedSpeechWhereTheSynthesiserPutItsPhones) {
  const SpokenText spoken = speak_text("hello world", "en");
  const PhoneTrack aligned = align_audio(spoken.audio, std::string("Hello, world!"));
  EXPECT_EQ(aligned.set, PhoneSet::arpabet);
  EXPECT_EQ(aligned.source, "pocketsphinx");
  EXPECT_NEAR(aligned.duration_s, spoken.audio.duration_s(), 1e-9);
  EXPECT_NO_THROW(validate_track(aligned));
  const std::vector<std::string> expected = {"HH", "AH", "L", "OW", "W", "ER", "L", "D"};
  const std::vector<std::string> alternative = {"HH", "EH", "L", "OW", "W", "ER", "L", "D"};  // cmudict's hello(2)
  const auto found = phones_of(aligned);
  EXPECT_TRUE(found == expected || found == alternative) << ::testing::PrintToString(found);
  for (const auto& [arpabet, espeak] : {std::pair{"HH", "h"}, {"L", "l"}, {"W", "w"}}) {
    const TimedUnit* a = first_unit(aligned, arpabet);
    const TimedUnit* e = first_unit(spoken.phones, espeak);
    ASSERT_TRUE(a && e) << arpabet;
    EXPECT_NEAR(a->start_s, e->start_s, 0.06) << arpabet;
  }
}

std::vector<double> middles_of(const PhoneTrack& track, const std::vector<std::string>& labels) {
  std::vector<double> middles;
  for (const TimedUnit& u : track.units)
    if (std::find(labels.begin(), labels.end(), u.label) != labels.end()) middles.push_back((u.start_s + u.end_s) / 2);
  return middles;
}

// A longer sentence, whose synthetic voice the model matches poorly enough that the grammar
// search's default beams lost its path: every lip closure espeak-ng made is aligned, in order, its
// middle within 80 ms of the synthesiser's (the closure tolerance of docs/accuracy.md, "Speech
// alignment"; measured at most 41 ms: espeak-ng's b after v is 23 ms long, the aligner's 100 ms).
TEST(SpeechAlignment, EveryLipClosureOfASynthesisedSentenceIsAligned) {
  const std::string sentence = "He might even have been made amiable himself, had he married a more amiable woman.";
  const SpokenText spoken = speak_text(sentence, "en");
  const PhoneTrack aligned = align_audio(spoken.audio, sentence);
  const auto made = middles_of(spoken.phones, {"p", "b", "m"});
  const auto found = middles_of(aligned, {"P", "B", "M"});
  ASSERT_EQ(found.size(), made.size());
  ASSERT_GE(made.size(), 8u);
  for (std::size_t i = 0; i < made.size(); ++i) EXPECT_NEAR(found[i], made[i], 0.08) << "closure " << i;
}

TEST(SpeechAlignment, ResamplingKeepsTheLength) {
  Audio tone{22050, std::vector<std::int16_t>(22050 * 3 / 2)};
  for (std::size_t i = 0; i < tone.samples.size(); ++i) tone.samples[i] = std::int16_t(9000 * std::sin(0.05 * double(i)));
  const Audio down = resample(tone, 16000);
  EXPECT_EQ(down.sample_rate, 16000);
  EXPECT_NEAR(down.duration_s(), tone.duration_s(), 1.0 / 16000);
  // A 175 Hz tone keeps its loudness (an RMS of 9000 / sqrt 2 away from the converter's edges).
  double sum = 0;
  for (std::size_t i = 1600; i < down.samples.size() - 1600; ++i) sum += double(down.samples[i]) * down.samples[i];
  EXPECT_NEAR(std::sqrt(sum / double(down.samples.size() - 3200)), 9000 / std::sqrt(2.0), 100);
}

TEST(SpeechAlignment, BadAudioAndTranscriptsAreRefused) {
  auto expect_malformed = [](const std::function<void()>& call, const std::string& words) {
    try {
      call();
      ADD_FAILURE() << "no error; expected one saying '" << words << "'";
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::malformed) << e.what();
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  expect_malformed([] { align_audio(Audio{16000, {}}, std::nullopt); }, "--audio");
  expect_malformed([] { align_audio(Audio{0, {1, 2, 3}}, std::nullopt); }, "--audio");
  const SpokenText hi = speak_text("hi", "en");
  expect_malformed([&] { align_audio(hi.audio, std::string(" ,.! ")); }, "the transcript has no words");
  expect_malformed([&] { align_audio(hi.audio, std::string("and mister john dashwood had then leisure to consider how much")); },
                   "cannot align");
  // Shorter than one of the decoder's frames: nothing to align words to, and silence without them.
  const Audio blip{8000, std::vector<std::int16_t>(40, 3000)};
  expect_malformed([&] { align_audio(blip, std::string("hi")); }, "cannot align");
  const PhoneTrack quiet = align_audio(blip, std::nullopt);
  ASSERT_EQ(quiet.units.size(), 1u);
  EXPECT_EQ(quiet.units[0].label, "SIL");
  EXPECT_NEAR(quiet.units[0].end_s, blip.duration_s(), 1e-9);
}

}  // namespace
}  // namespace facecap::lipsync
