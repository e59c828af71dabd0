// espeak-ng speaks text through its library, and its phoneme events time the track
// (speech_synthesis.h); Japanese text in kanji is read through MeCab first (japanese_reading.h).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "facecap/core/error.h"
#include "facecap/lipsync/japanese_reading.h"
#include "facecap/lipsync/speech_synthesis.h"

namespace facecap::lipsync {
namespace {

std::vector<std::string> labels_of(const PhoneTrack& track) {
  std::vector<std::string> labels;
  for (const TimedUnit& u : track.units) labels.push_back(u.label);
  return labels;
}

bool has(const std::vector<std::string>& labels, const std::string& label) {
  return std::find(labels.begin(), labels.end(), label) != labels.end();
}

double rms_within(const Audio& audio, double start_s, double end_s) {
  const auto first = std::size_t(start_s * audio.sample_rate), last = std::size_t(end_s * audio.sample_rate);
  double sum = 0;
  for (std::size_t i = first; i < last && i < audio.samples.size(); ++i) sum += double(audio.samples[i]) * audio.samples[i];
  return last > first ? std::sqrt(sum / double(last - first)) : 0;
}

void expect_error(const std::function<void()>& call, ErrorKind kind, const std::string& words) {
  try {
    call();
    ADD_FAILURE() << "no error; expected one saying '" << words << "'";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), kind) << e.what();
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

TEST(SpeechSynthesis, HelloWorldGivesAudioAndPhonesOfTheSameLength) {
  const SpokenText spoken = speak_text("hello world", "en");
  ASSERT_GT(spoken.audio.sample_rate, 0);
  EXPECT_GT(spoken.audio.duration_s(), 0.4);  // two words at espeak-ng's 175 words a minute
  EXPECT_EQ(spoken.phones.set, PhoneSet::espeak);
  EXPECT_EQ(spoken.phones.language, "en");
  ASSERT_FALSE(spoken.phones.units.empty());
  EXPECT_EQ(spoken.phones.units.front().start_s, 0.0);
  EXPECT_NEAR(spoken.phones.units.back().end_s, spoken.audio.duration_s(), 1e-3);
  EXPECT_NEAR(spoken.phones.duration_s, spoken.audio.duration_s(), 1e-9);
  EXPECT_NO_THROW(validate_track(spoken.phones));
  const auto labels = labels_of(spoken.phones);
  for (const char* expected : {"h", "l", "w", "d"}) EXPECT_TRUE(has(labels, expected)) << expected;
}

// The event times are the sound's: the vowels are loud, the pause at the end is quiet.
TEST(SpeechSynthesis, PhonemeTimesFollowTheSound) {
  const SpokenText spoken = speak_text("hello world", "en");
  double vowels = 0, pauses = 0;
  for (const TimedUnit& u : spoken.phones.units) {
    if (u.label == "oU" || u.label == "3:") vowels = std::max(vowels, rms_within(spoken.audio, u.start_s, u.end_s));
    if (u.label == "_") pauses = std::max(pauses, rms_within(spoken.audio, u.start_s + 0.02, u.end_s));
  }
  EXPECT_GT(vowels, 1000);
  EXPECT_LT(pauses, vowels / 20) << "a pause as loud as a vowel: the events and the audio disagree";
}

TEST(SpeechSynthesis, JapaneseKanaSpeaksThePronunciation) {
  const SpokenText spoken = speak_text("こんにちは、ぼくはロボットです。", "ja");
  EXPECT_EQ(spoken.phones.language, "ja");
  EXPECT_GT(spoken.audio.duration_s(), 1.0);
  EXPECT_NEAR(spoken.phones.units.back().end_s, spoken.audio.duration_s(), 1e-3);
  const auto labels = labels_of(spoken.phones);
  // The particle は is spoken "wa" (MeCab's pronunciation), not "ha" as espeak-ng reads the letter.
  EXPECT_TRUE(has(labels, "w"));
  EXPECT_FALSE(has(labels, "h"));
  for (const char* expected : {"k", "o", "b", "r`", "t", "d", "e", "s", "u", "_"}) EXPECT_TRUE(has(labels, expected)) << expected;
}

// espeak-ng 1.51 alone spells each kanji out in English ("Chinese letter"); read through MeCab,
// kanji and kana say the same.
TEST(SpeechSynthesis, JapaneseKanjiSaysWhatItsKanaSay) {
  const SpokenText kanji = speak_text("日本語を話します", "ja");
  const SpokenText kana = speak_text("にほんごをはなします", "ja");
  EXPECT_EQ(labels_of(kanji.phones), labels_of(kana.phones));
  EXPECT_FALSE(has(labels_of(kanji.phones), "tS")) << "a kanji spelled out in English";
  EXPECT_EQ(japanese_reading("日本語を話します", "--text"), "ニホンゴヲハナシマス");
  // The particle へ as spoken ("e"), long vowels as the prolonged-sound mark, which the voice lengthens.
  EXPECT_EQ(japanese_reading("東京へ行きます。", "--text"), "トーキョーエイキマス。");
  const auto tokyo = labels_of(speak_text("東京へ行きます。", "ja").phones);
  EXPECT_FALSE(has(tokyo, "h"));
  EXPECT_TRUE(has(tokyo, "_j"));  // the small ョ
}

TEST(SpeechSynthesis, BadTextAndLanguagesAreRefused) {
  expect_error([] { speak_text("", "en"); }, ErrorKind::malformed, "the text is empty");
  expect_error([] { speak_text(" \n\t", "ja"); }, ErrorKind::malformed, "the text is empty");
  expect_error([] { speak_text("hello", "fr"); }, ErrorKind::usage, "--lang");
  expect_error([] { speak_text("caf\xe9", "en"); }, ErrorKind::malformed, "not UTF-8");
  expect_error([] { speak_text("...", "en"); }, ErrorKind::malformed, "nothing espeak-ng can speak");
  expect_error([] { speak_text("これはABCです", "ja"); }, ErrorKind::malformed, "'ABC' has no Japanese reading");
}

}  // namespace
}  // namespace facecap::lipsync
